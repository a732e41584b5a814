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
      "type",
      [](const YAML::Node& node, const YamlPath& path, ObservationConfig&) {
        if (YamlCodec<std::string>::Read(node, path) != kObservationType) {
          path.Fail("only \"Kinematics\" is supported, got " + DescribeYaml(node));
        }
      },
      [](const ObservationConfig&) { return Json(kObservationType); });
  table.Add("vehicles_count", &ObservationConfig::vehicles_count)
      .Add("features", &ObservationConfig::features)
      .Add("normalize", &ObservationConfig::normalize)
      .Add("absolute", &ObservationConfig::absolute)
      .Add("see_behind", &ObservationConfig::see_behind)
      .Add("clip", &ObservationConfig::clip)
      .Add("order", &ObservationConfig::order);
  return table;
}

// A read-only key whose value must be `required` (anything else would change the simulation).
template <typename T, typename S>
void AddFixed(FieldTable<S>& table, const std::string& key, T required,
              const std::string& meaning) {
  table.AddCustom(
      key,
      [required, meaning](const YAML::Node& node, const YamlPath& path, S&) {
        if (YamlCodec<T>::Read(node, path) != required) {
          path.Fail("only " + YamlCodec<T>::Write(required).dump() + " is supported (" + meaning +
                    "), got " + DescribeYaml(node));
        }
      },
      nullptr);
}

// A read-only key of type T with no effect on the simulation: type-checked, then ignored.
template <typename T>
void AddInert(FieldTable<env::HighwayConfig>& table, const std::string& key) {
  table.AddCustom(
      key,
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
  table.AddCustom(
      "action",
      [action](const YAML::Node& node, const YamlPath& path, env::HighwayConfig&) {
        NoFields none;
        action.Read(node, path, none);
      },
      nullptr);
  AddFixed<int>(table, "controlled_vehicles", 1, "one ego vehicle");
  AddFixed<std::string>(table, "other_vehicles_type", "highway_env.vehicle.behavior.IDMVehicle",
                        "IDM/MOBIL traffic");
  AddFixed<bool>(table, "manual_control", false, "the agent's actions drive the ego");
  AddInert<double>(table, "lane_change_reward");                // highway-env computes no such term
  AddInert<bool>(table, "neighbour_vehicles_connected_lanes");  // one road segment: no effect
  AddInert<int>(table, "screen_width");
  AddInert<int>(table, "screen_height");
  AddInert<std::array<double, 2>>(table, "centering_position");
  AddInert<double>(table, "scaling");
  AddInert<bool>(table, "show_trajectories");
  AddInert<bool>(table, "render_agent");
  AddInert<std::optional<bool>>(table, "offscreen_rendering");
  AddInert<bool>(table, "real_time_rendering");
}

FieldTable<env::HighwayConfig> MakeEnvTable() {
  using env::HighwayConfig;
  FieldTable<HighwayConfig> table;
  // highway-env's own keys, in its default_config order.
  table.AddSection("observation", &HighwayConfig::observation, MakeObservationTable())
      .Add("simulation_frequency", &HighwayConfig::simulation_frequency)
      .Add("policy_frequency", &HighwayConfig::policy_frequency)
      .Add("lanes_count", &HighwayConfig::lanes_count)
      .Add("vehicles_count", &HighwayConfig::vehicles_count)
      .Add("initial_lane_id", &HighwayConfig::initial_lane_id)
      .Add("duration", &HighwayConfig::duration)
      .Add("ego_spacing", &HighwayConfig::ego_spacing)
      .Add("vehicles_density", &HighwayConfig::vehicles_density)
      .Add("collision_reward", &HighwayConfig::collision_reward)
      .Add("right_lane_reward", &HighwayConfig::right_lane_reward)
      .Add("high_speed_reward", &HighwayConfig::high_speed_reward)
      .Add("reward_speed_range", &HighwayConfig::reward_speed_range)
      .Add("normalize_reward", &HighwayConfig::normalize_reward)
      .Add("offroad_terminal", &HighwayConfig::offroad_terminal)
      // The FullCycle authors' reward (reference §2.5) as a named option.
      .Add("reward_function", &HighwayConfig::reward_function)
      .Add("correct_act_reward", &HighwayConfig::correct_act_reward)
      // highway-fast-v0's traffic-only collision skip, and FullCycle's changed constants.
      .Add("traffic_collisions", &HighwayConfig::traffic_collisions)
      .Add("speed_limit", &HighwayConfig::speed_limit)
      .Add("ego_initial_speed", &HighwayConfig::ego_initial_speed)
      .Add("ego_target_speeds", &HighwayConfig::ego_target_speeds)
      .Add("ego_speed_tau", &HighwayConfig::ego_speed_tau)
      .Add("ego_braking_factor", &HighwayConfig::ego_braking_factor)
      .Add("traffic_spawn_speed", &HighwayConfig::traffic_spawn_speed)
      .Add("spawn_spacing_base", &HighwayConfig::spawn_spacing_base);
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
