// Field table of the `env:` section (highway-env 1.12.1 key names plus FullCycle's constants).
#include "lib/env_config_yaml.h"

#include <algorithm>
#include <fstream>

#include "lib/config_file.h"

namespace fullcycle::lib {

// The reward function by its name.
template <>
struct YamlCodec<env::RewardFunction> {
  static env::RewardFunction Read(const YAML::Node& node, const YamlPath& path) {
    const std::string name = YamlCodec<std::string>::Read(node, path);
    if (const auto function = env::RewardFunctionFromName(name)) return *function;
    path.Fail("unknown value \"" + name + "\"; allowed: " + JoinNames(env::RewardFunctionNames()));
  }
  static std::string Type() { return "string"; }
  static Json Write(env::RewardFunction function) {
    return std::string(env::RewardFunctionName(function));
  }
};

// Observation features by their highway-env names.
template <>
struct YamlCodec<env::Feature> {
  static env::Feature Read(const YAML::Node& node, const YamlPath& path) {
    const std::string name = YamlCodec<std::string>::Read(node, path);
    if (const auto feature = env::FeatureFromName(name)) return *feature;
    path.Fail("unknown feature \"" + name +
              "\"; valid features: " + JoinNames(env::FeatureNames()));
  }
  static std::string Type() { return "string"; }
  static Json Write(env::Feature feature) { return std::string(env::FeatureName(feature)); }
};

namespace {

constexpr const char* kPresetKey = "preset";
constexpr const char* kEnvKey = "env";
// highway-env's observation type; the only one the native model has.
constexpr const char* kObservationType = "Kinematics";

FieldTable<env::ObservationConfig> MakeObservationTable() {
  using env::ObservationConfig;
  FieldTable<ObservationConfig> table;
  table.AddCustom(
      "type", "string", {"highway-env's observation type", OneOf({kObservationType})},
      [](const YAML::Node& node, const YamlPath& path, ObservationConfig&) {
        if (YamlCodec<std::string>::Read(node, path) != kObservationType) {
          path.Fail("only \"Kinematics\" is supported, got " + DescribeYaml(node));
        }
      },
      [](const ObservationConfig&) { return Json(kObservationType); });
  table
      .Add("vehicles_count", &ObservationConfig::vehicles_count,
           {"rows of the observation, the ego's row included",
            Range(env::kMinObservedVehicles, env::kMaxObservedVehicles)})
      .Add("features", &ObservationConfig::features,
           {"columns of the observation, in this order",
            OneOf(env::FeatureNames()).And("at least one, each at most once")})
      .Add("normalize", &ObservationConfig::normalize,
           {"map x, y, vx, vy to [-1, 1] with the automatic ranges"})
      .Add("absolute", &ObservationConfig::absolute,
           {"other rows in world coordinates instead of relative to the ego"})
      .Add("see_behind", &ObservationConfig::see_behind,
           {"also observe vehicles more than 10 m behind the ego"})
      .Add("clip", &ObservationConfig::clip, {"clip normalised values to [-1, 1]"})
      .Add("order", &ObservationConfig::order,
           {"row order: by distance |dx| to the ego", OneOf({"sorted"})});
  return table;
}

// A read-only key whose value must be `required` (anything else would change the simulation).
template <typename T, typename S>
void AddFixed(FieldTable<S>& table, const std::string& key, const T& required,
              const std::string& meaning) {
  const std::string shown = DefaultText(YamlCodec<T>::Write(required));
  table.AddCustom(
      key, YamlCodec<T>::Type(),
      {"highway-env's key, one value supported: " + meaning, OneOf({shown})},
      [required, meaning](const YAML::Node& node, const YamlPath& path, S&) {
        if (YamlCodec<T>::Read(node, path) != required) {
          path.Fail("only " + YamlCodec<T>::Write(required).dump() + " is supported (" + meaning +
                    "), got " + DescribeYaml(node));
        }
      },
      nullptr, shown);
}

// A read-only key of type T with no effect on the simulation: type-checked, then ignored.
template <typename T>
void AddInert(FieldTable<env::HighwayConfig>& table, const std::string& key,
              const std::string& why) {
  table.AddCustom(
      key, YamlCodec<T>::Type(), {"highway-env's key, accepted and ignored: " + why},
      [](const YAML::Node& node, const YamlPath& path, env::HighwayConfig&) {
        YamlCodec<T>::Read(node, path);
      },
      nullptr);
}

// The rest of highway-env's default_config, so that a full gym config reads: keys with a single
// supported value, and keys that only affect rendering (or nothing at all).
void AddHighwayEnvReadOnlyKeys(FieldTable<env::HighwayConfig>& table) {
  struct NoFields {};
  FieldTable<NoFields> action;  // only the type: other action keys would change the ego
  AddFixed<std::string>(action, "type", "DiscreteMetaAction", "the five meta-actions");
  table.AddCheckedSection("action", action);
  AddFixed<int>(table, "controlled_vehicles", 1, "one ego vehicle");
  AddFixed<std::string>(table, "other_vehicles_type", "highway_env.vehicle.behavior.IDMVehicle",
                        "IDM/MOBIL traffic");
  AddFixed<bool>(table, "manual_control", false, "the agent's actions drive the ego");
  AddInert<double>(table, "lane_change_reward", "highway-env computes no such term");
  AddInert<bool>(table, "neighbour_vehicles_connected_lanes", "one road segment, no effect");
  const std::string rendering = "rendering only";
  AddInert<int>(table, "screen_width", rendering);
  AddInert<int>(table, "screen_height", rendering);
  AddInert<std::array<double, 2>>(table, "centering_position", rendering);
  AddInert<double>(table, "scaling", rendering);
  AddInert<bool>(table, "show_trajectories", rendering);
  AddInert<bool>(table, "render_agent", rendering);
  AddInert<std::optional<bool>>(table, "offscreen_rendering", rendering);
  AddInert<bool>(table, "real_time_rendering", rendering);
}

// highway-env's own keys of the road, the traffic and the episode, in its default_config order.
void AddHighwayEnvKeys(FieldTable<env::HighwayConfig>& table) {
  using env::HighwayConfig;
  table.AddSection("observation", &HighwayConfig::observation, MakeObservationTable())
      .Add("simulation_frequency", &HighwayConfig::simulation_frequency,
           {"[Hz] integration rate", Range(1, env::kMaxSimulationFrequency)})
      .Add("policy_frequency", &HighwayConfig::policy_frequency,
           {"[Hz] decision rate: one action per 1/policy_frequency s",
            AtLeast(1).Given("<= simulation_frequency")})
      .Add("lanes_count", &HighwayConfig::lanes_count,
           {"number of parallel lanes", Range(1, env::kMaxLanes)})
      .Add("vehicles_count", &HighwayConfig::vehicles_count,
           {"traffic vehicles, the ego excluded", Range(0, env::kMaxVehicles)})
      .Add("initial_lane_id", &HighwayConfig::initial_lane_id,
           {"the ego's lane; null = drawn at random", Rule("[0, lanes_count - 1]")})
      .Add("duration", &HighwayConfig::duration,
           {"[s] episode length (truncation)", AboveUpTo(0, env::kMaxDuration)})
      .Add("ego_spacing", &HighwayConfig::ego_spacing,
           {"spacing factor of the ego's spawn", Above(0)})
      .Add("vehicles_density", &HighwayConfig::vehicles_density,
           {"traffic density: the spawn spacing factor is 1 / density", Above(0)})
      .Add("collision_reward", &HighwayConfig::collision_reward,
           {"reward weight of a crash",
            Finite().Given("differs from the best reward's weights when normalize_reward")})
      .Add("right_lane_reward", &HighwayConfig::right_lane_reward,
           {"highway_env reward: weight of the (target) lane index", Finite()})
      .Add("high_speed_reward", &HighwayConfig::high_speed_reward,
           {"reward weight of the speed mapped by reward_speed_range", Finite()})
      .Add("reward_speed_range", &HighwayConfig::reward_speed_range,
           {"[m/s] the speeds mapped to 0 and 1 by the speed reward",
            Rule("[low, high], finite, low < high")})
      .Add("normalize_reward", &HighwayConfig::normalize_reward,
           {"rescale the reward affinely to [0, 1]"})
      .Add("offroad_terminal", &HighwayConfig::offroad_terminal,
           {"end the episode when the ego leaves the road"});
}

// The FullCycle authors' reward (docs/authors-code.md §2.5) as a named option, highway-fast-v0's
// traffic-only collision skip, and the constants the authors changed (§3.3).
void AddFullCycleKeys(FieldTable<env::HighwayConfig>& table) {
  using env::HighwayConfig;
  const Allowed speed = Range(-env::kMaxConfigSpeed, env::kMaxConfigSpeed);
  table
      .Add("reward_function", &HighwayConfig::reward_function,
           {"the per-step reward: highway-env's, or the FullCycle authors' (speed, reasonable "
            "action, crash)",
            OneOf(env::RewardFunctionNames())})
      .Add("correct_act_reward", &HighwayConfig::correct_act_reward,
           {"reference reward: weight of a reasonable action", Finite()})
      .Add("traffic_collisions", &HighwayConfig::traffic_collisions,
           {"false: only pairs with the ego collide (highway-fast-v0)"})
      .Add("speed_limit", &HighwayConfig::speed_limit,
           {"[m/s] the road's speed limit", AboveUpTo(0, env::kMaxConfigSpeed)})
      .Add("ego_initial_speed", &HighwayConfig::ego_initial_speed,
           {"[m/s] the ego's spawn speed", speed})
      .Add("ego_target_speeds", &HighwayConfig::ego_target_speeds,
           {"[m/s] the ego's target speeds (FASTER / SLOWER step through them)",
            speed.And("strictly increasing, at least one")})
      .Add("ego_speed_tau", &HighwayConfig::ego_speed_tau,
           {"[s] the ego's speed controller time constant (KP_A = 1 / tau)", Above(0)})
      .Add("ego_braking_factor", &HighwayConfig::ego_braking_factor,
           {"multiplies the ego's speed command when it decelerates", Above(0)})
      .Add("traffic_spawn_speed", &HighwayConfig::traffic_spawn_speed,
           {"[m/s] traffic spawn speed; null = U(0.7, 0.8) x speed_limit",
            Range(0, env::kMaxConfigSpeed)})
      .Add("spawn_spacing_base", &HighwayConfig::spawn_spacing_base,
           {"[m] base gap of the traffic spawn (gap = base + speed)", Finite()});
}

FieldTable<env::HighwayConfig> MakeEnvTable() {
  FieldTable<env::HighwayConfig> table;
  AddHighwayEnvKeys(table);
  AddFullCycleKeys(table);
  AddHighwayEnvReadOnlyKeys(table);
  return table;
}

std::string ReadPreset(const YAML::Node& section, const YamlPath& path,
                       const std::optional<std::string>& preset_override) {
  std::string preset = kDefaultPreset;
  if (section.IsMap() && section[kPresetKey]) {
    preset = YamlCodec<std::string>::Read(section[kPresetKey], path.Child(kPresetKey));
  }
  if (preset_override) preset = *preset_override;
  const auto& names = env::PresetNames();
  if (std::find(names.begin(), names.end(), preset) == names.end()) {
    path.Child(kPresetKey)
        .Fail("unknown preset \"" + preset + "\"; valid presets: " + JoinNames(names));
  }
  return preset;
}

}  // namespace

const FieldTable<env::HighwayConfig>& EnvFieldTable() {
  static const FieldTable<env::HighwayConfig> table = MakeEnvTable();
  return table;
}

std::vector<KeyRow> EnvKeyRows(const std::string& preset) {
  std::vector<KeyRow> rows = {{kPresetKey, "string", kDefaultPreset, OneOf(env::PresetNames()),
                               "the env id whose defaults the other keys override"}};
  for (KeyRow& row : EnvFieldTable().Rows(env::PresetConfig(preset))) rows.push_back(row);
  return rows;
}

EnvSection ReadEnvSection(const YAML::Node& section, const std::string& file,
                          const std::optional<std::string>& preset_override) {
  const YamlPath path(file, kEnvKey);
  EnvSection result;
  result.preset = ReadPreset(section, path, preset_override);
  result.config = env::PresetConfig(result.preset);
  EnvFieldTable().Read(section, path, result.config, {kPresetKey});
  try {
    env::Validate(result.config, kEnvKey);
  } catch (const env::ConfigError& error) {
    throw ConfigError(file + ": " + error.what());
  }
  return result;
}

EnvSection LoadEnvSection(const std::string& file,
                          const std::optional<std::string>& preset_override) {
  if (!std::ifstream(file)) throw ConfigError(file + ": cannot open the file");
  // An experiment config may take its env from included files (`defaults:` / `base:`).
  const YAML::Node root = LoadConfigTree(file);
  if (!root[kEnvKey]) {
    std::vector<std::string> keys;
    for (const auto& entry : root) keys.push_back(entry.first.Scalar());
    throw ConfigError(file + ": env: missing section (the file has: " + JoinNames(keys) + ")");
  }
  return ReadEnvSection(root[kEnvKey], file, preset_override);
}

Json EnvConfigToJson(const env::HighwayConfig& config) { return EnvFieldTable().Write(config); }

Json EnvSectionToJson(const EnvSection& section) {
  Json object = Json::object();
  object[kPresetKey] = section.preset;
  const Json fields = EnvConfigToJson(section.config);
  for (const auto& [key, value] : fields.items()) object[key] = value;
  return object;
}

std::string EnvSectionToYamlText(const EnvSection& section) {
  Json root = Json::object();
  root[kEnvKey] = EnvSectionToJson(section);
  return JsonToYamlText(root);
}

}  // namespace fullcycle::lib
