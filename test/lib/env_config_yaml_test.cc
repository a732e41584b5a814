// The `env:` section reader: presets (highway/SPEC.md section 1), every rejected input with its
// file and key path, and the round trip of the effective config.
#include "lib/env_config_yaml.h"

#include <catch2/catch.hpp>
#include <fstream>
#include <string>

#include "env/config.h"
#include "temp_dir.h"

namespace fullcycle::lib {
namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

constexpr const char* kFile = "cfg.yaml";

// The error message of reading `body` as an `env:` section ("" if it reads fine).
std::string ErrorOf(const std::string& body) {
  try {
    ReadEnvSection(YAML::Load(body), kFile);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

EnvSection Read(const std::string& body) { return ReadEnvSection(YAML::Load(body), kFile); }

TEST_CASE("highway-v0 preset has highway-env's defaults", "[config]") {
  const env::HighwayConfig config = env::PresetConfig("highway-v0");
  CHECK(config.lanes_count == 4);
  CHECK(config.vehicles_count == 50);
  CHECK(config.simulation_frequency == 15);
  CHECK(config.policy_frequency == 1);
  CHECK(config.duration == 40.0);
  CHECK(config.ego_spacing == 2.0);
  CHECK(config.vehicles_density == 1.0);
  CHECK_FALSE(config.initial_lane_id.has_value());
  CHECK(config.collision_reward == -1.0);
  CHECK(config.right_lane_reward == 0.1);
  CHECK(config.high_speed_reward == 0.4);
  CHECK(config.reward_speed_range == std::array<double, 2>{20.0, 30.0});
  CHECK(config.normalize_reward);
  CHECK_FALSE(config.offroad_terminal);
  CHECK(config.traffic_collisions);
  CHECK(config.observation.vehicles_count == 5);
  CHECK(config.observation.features ==
        std::vector<env::Feature>{env::Feature::kPresence, env::Feature::kX, env::Feature::kY,
                                  env::Feature::kVx, env::Feature::kVy});
  CHECK(config.observation.normalize);
  CHECK_FALSE(config.observation.absolute);
  CHECK_FALSE(config.observation.see_behind);
  CHECK(config.observation.clip);
  CHECK(config.observation.order == "sorted");
  CHECK(config.speed_limit == 30.0);
  CHECK(config.ego_initial_speed == 25.0);
  CHECK(config.ego_target_speeds == std::vector<double>{20.0, 25.0, 30.0});
  CHECK(config.ego_speed_tau == 0.6);
  CHECK(config.ego_braking_factor == 1.0);
  CHECK_FALSE(config.traffic_spawn_speed.has_value());
  CHECK(config.spawn_spacing_base == 12.0);
  CHECK_NOTHROW(env::Validate(config));
}

TEST_CASE("highway-fast-v0 preset differs from highway-v0 only where highway-env's does",
          "[config]") {
  const env::HighwayConfig fast = env::PresetConfig("highway-fast-v0");
  env::HighwayConfig expected = env::PresetConfig("highway-v0");
  expected.simulation_frequency = 5;
  expected.lanes_count = 3;
  expected.vehicles_count = 20;
  expected.duration = 30.0;
  expected.ego_spacing = 1.5;
  expected.traffic_collisions = false;
  CHECK(EnvConfigToJson(fast) == EnvConfigToJson(expected));
  CHECK(env::PresetNames() == std::vector<std::string>{"highway-v0", "highway-fast-v0"});
  CHECK_THROWS_AS(env::PresetConfig("highway-v1"), env::ConfigError);
}

TEST_CASE("a section picks its preset and overrides single keys", "[config]") {
  const EnvSection empty = ReadEnvSection(YAML::Node(), kFile);
  CHECK(empty.preset == "highway-v0");
  CHECK(EnvConfigToJson(empty.config) == EnvConfigToJson(env::PresetConfig("highway-v0")));

  const EnvSection fast = Read(
      "preset: highway-fast-v0\nlanes_count: 5\n"
      "observation: {type: Kinematics, vehicles_count: 7}\n"
      "initial_lane_id: 4\nduration: 12\n");
  CHECK(fast.preset == "highway-fast-v0");
  CHECK(fast.config.lanes_count == 5);
  CHECK(fast.config.simulation_frequency == 5);  // from the preset
  CHECK_FALSE(fast.config.traffic_collisions);
  CHECK(fast.config.observation.vehicles_count == 7);
  CHECK(fast.config.observation.features.size() == 5);  // untouched observation keys remain
  CHECK(fast.config.initial_lane_id == 4);
  CHECK(fast.config.duration == 12.0);
  CHECK(Read("initial_lane_id: null").config.initial_lane_id == std::nullopt);
  CHECK(Read("traffic_spawn_speed: ~").config.traffic_spawn_speed == std::nullopt);

  const EnvSection overridden =
      ReadEnvSection(YAML::Load("preset: highway-fast-v0"), kFile, std::string("highway-v0"));
  CHECK(overridden.preset == "highway-v0");
  CHECK(overridden.config.lanes_count == 4);
}

TEST_CASE("unknown keys are rejected with the list of valid keys", "[config]") {
  const std::string top = ErrorOf("lane_count: 3");
  CHECK_THAT(top, StartsWith("cfg.yaml: env.lane_count: unknown key; valid keys: preset, "));
  for (const auto& key : EnvFieldTable().Keys()) CHECK_THAT(top, Contains(key));
  CHECK_THAT(top, Contains("spawn_spacing_base"));
  const std::string nested = ErrorOf("observation: {vehicle_count: 3}");
  CHECK_THAT(nested, StartsWith("cfg.yaml: env.observation.vehicle_count: unknown key; "
                                "valid keys: type, vehicles_count, features, normalize, "
                                "absolute, see_behind, clip, order"));
  CHECK_THAT(ErrorOf("preset: highway-v1"),
             StartsWith("cfg.yaml: env.preset: unknown preset \"highway-v1\"; valid presets: "
                        "highway-v0, highway-fast-v0"));
  CHECK_THAT(ErrorOf("observation: {type: Grayscale}"),
             StartsWith("cfg.yaml: env.observation.type: only \"Kinematics\" is supported"));
  CHECK_THAT(ErrorOf("observation: {features: [presence, speed]}"),
             StartsWith("cfg.yaml: env.observation.features[1]: unknown feature \"speed\"; "
                        "valid features: presence, x, y, vx, vy, heading, cos_h, sin_h"));
}

TEST_CASE("a full highway-env config reads; its other keys must keep their one value", "[config]") {
  // highway-env 1.12.1 highway-v0's default_config, as recorded in the golden headers.
  const EnvSection full = Read(
      "{observation: {type: Kinematics}, action: {type: DiscreteMetaAction}, "
      "simulation_frequency: 10, policy_frequency: 1, "
      "other_vehicles_type: highway_env.vehicle.behavior.IDMVehicle, screen_width: 600, "
      "screen_height: 150, centering_position: [0.3, 0.5], scaling: 5.5, "
      "show_trajectories: false, render_agent: true, offscreen_rendering: true, "
      "manual_control: false, real_time_rendering: false, "
      "neighbour_vehicles_connected_lanes: false, lanes_count: 5, vehicles_count: 19, "
      "controlled_vehicles: 1, initial_lane_id: null, duration: 40, ego_spacing: 2, "
      "vehicles_density: 1, collision_reward: -1, right_lane_reward: 0.1, "
      "high_speed_reward: 0.4, lane_change_reward: 0, reward_speed_range: [20, 32], "
      "normalize_reward: true, offroad_terminal: false}");
  env::HighwayConfig expected = env::PresetConfig("highway-v0");
  expected.simulation_frequency = 10;
  expected.lanes_count = 5;
  expected.vehicles_count = 19;
  expected.reward_speed_range = {20.0, 32.0};
  CHECK(EnvConfigToJson(full.config) == EnvConfigToJson(expected));
  CHECK_FALSE(EnvConfigToJson(full.config).contains("screen_width"));  // read-only keys

  CHECK(ErrorOf("controlled_vehicles: 2") ==
        "cfg.yaml: env.controlled_vehicles: only 1 is supported (one ego vehicle), got 2");
  CHECK(ErrorOf("manual_control: true") ==
        "cfg.yaml: env.manual_control: only false is supported (the agent's actions drive the "
        "ego), got true");
  CHECK(ErrorOf("other_vehicles_type: highway_env.vehicle.behavior.LinearVehicle") ==
        "cfg.yaml: env.other_vehicles_type: only \"highway_env.vehicle.behavior.IDMVehicle\" "
        "is supported (IDM/MOBIL traffic), got highway_env.vehicle.behavior.LinearVehicle");
  CHECK(ErrorOf("action: {type: ContinuousAction}") ==
        "cfg.yaml: env.action.type: only \"DiscreteMetaAction\" is supported (the five "
        "meta-actions), got ContinuousAction");
  CHECK(ErrorOf("action: {type: DiscreteMetaAction, target_speeds: [10, 20]}") ==
        "cfg.yaml: env.action.target_speeds: unknown key; valid keys: type");
  CHECK(ErrorOf("screen_width: wide") ==
        "cfg.yaml: env.screen_width: expected an integer, got wide");
}

TEST_CASE("values of the wrong type name the expected type", "[config]") {
  CHECK(ErrorOf("lanes_count: 2.5") == "cfg.yaml: env.lanes_count: expected an integer, got 2.5");
  CHECK(ErrorOf("lanes_count: \"5\"") ==
        "cfg.yaml: env.lanes_count: expected an integer, got the string \"5\"");
  CHECK(ErrorOf("lanes_count: five") == "cfg.yaml: env.lanes_count: expected an integer, got five");
  CHECK(ErrorOf("lanes_count: [4]") ==
        "cfg.yaml: env.lanes_count: expected an integer, got a list");
  CHECK(ErrorOf("lanes_count: 99999999999") ==
        "cfg.yaml: env.lanes_count: must be an integer in [-2147483648, 2147483647], got "
        "99999999999");
  CHECK(ErrorOf("duration: forty") == "cfg.yaml: env.duration: expected a number, got forty");
  CHECK(ErrorOf("duration: null") == "cfg.yaml: env.duration: expected a number, got null");
  CHECK(ErrorOf("normalize_reward: 1") ==
        "cfg.yaml: env.normalize_reward: expected a boolean (true or false), got 1");
  CHECK(ErrorOf("reward_speed_range: [20]") ==
        "cfg.yaml: env.reward_speed_range: expected a list of 2 values, got 1");
  CHECK(ErrorOf("reward_speed_range: 20") ==
        "cfg.yaml: env.reward_speed_range: expected a list of 2 values, got 20");
  CHECK(ErrorOf("reward_speed_range: [20, fast]") ==
        "cfg.yaml: env.reward_speed_range[1]: expected a number, got fast");
  CHECK(ErrorOf("observation: 5") ==
        "cfg.yaml: env.observation: expected a mapping of keys, got 5");
  CHECK(ErrorOf("observation: {features: presence}") ==
        "cfg.yaml: env.observation.features: expected a list, got presence");
  CHECK(ErrorOf("[1, 2]") == "cfg.yaml: env: expected a mapping of keys, got a list");
  CHECK(ErrorOf("lanes_count: 3\nlanes_count: 4") == "cfg.yaml: env.lanes_count: given twice");
  // Integral numbers are fine where a real is expected, and YAML's own spellings work.
  CHECK(ErrorOf("duration: 40\nego_spacing: +1.5e0\nnormalize_reward: False") == "");
}

TEST_CASE("out-of-range values name the key and the allowed range", "[config]") {
  struct Case {
    const char* body;
    const char* message;  // after "cfg.yaml: "
  };
  const Case cases[] = {
      {"lanes_count: 0", "env.lanes_count: must be >= 1, got 0"},
      {"vehicles_count: -1", "env.vehicles_count: must be >= 0, got -1"},
      {"simulation_frequency: 0", "env.simulation_frequency: must be >= 1, got 0"},
      {"policy_frequency: 0", "env.policy_frequency: must be >= 1, got 0"},
      {"policy_frequency: 20",
       "env.policy_frequency: must be <= simulation_frequency (15), got 20"},
      {"duration: 0", "env.duration: must be > 0, got 0"},
      {"duration: .inf", "env.duration: must be a finite number, got inf"},
      {"ego_spacing: -1", "env.ego_spacing: must be > 0, got -1"},
      {"vehicles_density: 0", "env.vehicles_density: must be > 0, got 0"},
      {"initial_lane_id: 4",
       "env.initial_lane_id: must be null or a lane id in [0, 3] (lanes_count - 1), got 4"},
      {"initial_lane_id: -1",
       "env.initial_lane_id: must be null or a lane id in [0, 3] (lanes_count - 1), got -1"},
      {"collision_reward: .nan", "env.collision_reward: must be a finite number, got nan"},
      {"reward_speed_range: [30, 20]",
       "env.reward_speed_range: must be strictly increasing ([low, high] with low < high), "
       "got [30, 20]"},
      {"reward_speed_range: [20, 20]",
       "env.reward_speed_range: must be strictly increasing ([low, high] with low < high), "
       "got [20, 20]"},
      {"collision_reward: 0.5",
       "env.collision_reward: must differ from high_speed_reward + right_lane_reward (0.5) "
       "when normalize_reward is true (the reward is rescaled by their difference), got 0.5"},
      {"observation: {vehicles_count: 1}", "env.observation.vehicles_count: must be >= 2, got 1"},
      {"observation: {features: []}",
       "env.observation.features: must list at least one of: presence, x, y, vx, vy, heading, "
       "cos_h, sin_h"},
      {"observation: {features: [x, y, x]}",
       "env.observation.features: lists \"x\" more than once"},
      {"observation: {order: shuffled}",
       "env.observation.order: must be \"sorted\" (\"shuffled\" is not supported), got "
       "\"shuffled\""},
      {"speed_limit: 0", "env.speed_limit: must be > 0, got 0"},
      {"ego_initial_speed: -.inf", "env.ego_initial_speed: must be a finite number, got -inf"},
      {"ego_target_speeds: []", "env.ego_target_speeds: must list at least one speed"},
      {"ego_target_speeds: [20, 30, 25]",
       "env.ego_target_speeds: must be strictly increasing (each speed above the previous), "
       "got [20, 30, 25]"},
      {"ego_speed_tau: 0", "env.ego_speed_tau: must be > 0, got 0"},
      {"ego_braking_factor: -2", "env.ego_braking_factor: must be > 0, got -2"},
      {"traffic_spawn_speed: -1", "env.traffic_spawn_speed: must be >= 0, got -1"},
      {"traffic_spawn_speed: 1e150",
       "env.traffic_spawn_speed: must be within +-1e+06 m/s, got 1e+150"},
      {"speed_limit: 1.5e6", "env.speed_limit: must be within +-1e+06 m/s, got 1500000"},
      {"ego_initial_speed: -2e6", "env.ego_initial_speed: must be within +-1e+06 m/s, got -2e+06"},
      {"ego_target_speeds: [20, 3e6]",
       "env.ego_target_speeds: must be within +-1e+06 m/s, got 3e+06"},
      {"spawn_spacing_base: .nan", "env.spawn_spacing_base: must be a finite number, got nan"},
      {"lanes_count: 21", "env.lanes_count: must be in [1, 20], got 21"},
      {"vehicles_count: 100000", "env.vehicles_count: must be in [0, 1000], got 100000"},
      {"simulation_frequency: 1001", "env.simulation_frequency: must be in [1, 1000], got 1001"},
      {"duration: 86401", "env.duration: must be in (0, 86400] s, got 86401"},
      {"observation: {vehicles_count: 1001}",
       "env.observation.vehicles_count: must be in [2, 1000], got 1001"},
      {"reward_function: capped",
       "env.reward_function: unknown value \"capped\"; allowed: highway_env, reference"},
      {"reward_function: reference\ncollision_reward: 1\nhigh_speed_reward: 0.5",
       "env.collision_reward: must differ from high_speed_reward + correct_act_reward (1) when "
       "normalize_reward is true (the reward is rescaled by their difference), got 1"},
  };
  for (const Case& c : cases) {
    INFO(c.body);
    CHECK(ErrorOf(c.body) == std::string(kFile) + ": " + c.message);
  }
  // The same reward weights are fine without normalisation, and the edges of ranges are valid.
  CHECK(ErrorOf("collision_reward: 0.5\nnormalize_reward: false") == "");
  CHECK(ErrorOf("initial_lane_id: 3\nvehicles_count: 0\npolicy_frequency: 15\n"
                "traffic_spawn_speed: 0\nego_target_speeds: [25]") == "");
  CHECK(ErrorOf("traffic_spawn_speed: 1e6\nspeed_limit: 1e6\nego_initial_speed: -1e6\n"
                "ego_target_speeds: [-1e6, 1e6]") == "");
  CHECK(ErrorOf("lanes_count: 20\nvehicles_count: 1000\nsimulation_frequency: 1000\n"
                "duration: 86400\nobservation: {vehicles_count: 1000}") == "");
}

TEST_CASE("the effective config round-trips through YAML text", "[config]") {
  EnvSection custom;
  custom.preset = "highway-fast-v0";
  custom.config = env::PresetConfig("highway-fast-v0");
  custom.config.lanes_count = 6;
  custom.config.initial_lane_id = 2;
  custom.config.duration = 0.1 + 0.2;  // 0.30000000000000004: exact digits survive
  custom.config.reward_speed_range = {18.5, 1e-5 + 31.0};
  custom.config.collision_reward = -1.0 / 3.0;
  custom.config.observation.features = {env::Feature::kX, env::Feature::kCosH, env::Feature::kSinH};
  custom.config.observation.absolute = true;
  custom.config.ego_target_speeds = {18.0, 24.0, 30.0, 36.0};
  custom.config.traffic_spawn_speed = 22.5;
  for (const EnvSection& section :
       {ReadEnvSection(YAML::Node(), kFile), Read("preset: highway-fast-v0"), custom}) {
    const std::string text = EnvSectionToYamlText(section);
    INFO(text);
    const YAML::Node root = YAML::Load(text);
    const EnvSection back = ReadEnvSection(root["env"], kFile);
    CHECK(back.preset == section.preset);
    CHECK(EnvSectionToJson(back) == EnvSectionToJson(section));
  }
  CHECK_THAT(EnvSectionToYamlText(custom), Contains("duration: 0.30000000000000004"));
}

TEST_CASE("config files: missing, unparsable, without an env section", "[config]") {
  const testing::TempDir dir;
  CHECK_THROWS_WITH(LoadEnvSection(dir.File("none.yaml")),
                    dir.File("none.yaml") + ": cannot open the file");
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir.File(name)) << text;
    return dir.File(name);
  };
  const std::string broken = write("broken.yaml", "env: [1, 2\n");
  CHECK_THROWS_WITH(LoadEnvSection(broken), StartsWith(broken + ": not valid YAML: "));
  const std::string typo = write("typo.yaml", "evn:\n  lanes_count: 3\nagent: {}\n");
  CHECK_THROWS_WITH(LoadEnvSection(typo),
                    typo + ": env: missing section (the file has: evn, agent)");
  const std::string bad = write("bad.yaml", "agent: {}\nenv:\n  lanes_count: 0\n");
  CHECK_THROWS_WITH(LoadEnvSection(bad), bad + ": env.lanes_count: must be >= 1, got 0");
  const std::string good = write("good.yaml", "env:\n  preset: highway-fast-v0\n");
  CHECK(LoadEnvSection(good).config.lanes_count == 3);
  CHECK(LoadEnvSection(good, std::string("highway-v0")).config.lanes_count == 4);
}

}  // namespace
}  // namespace fullcycle::lib
