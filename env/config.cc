// Presets (highway-env 1.12.1 `highway-v0`, `highway-fast-v0`), validation and feature names of
// the native highway model's configuration.
#include "env/config.h"

#include <charconv>
#include <cmath>
#include <cstddef>
#include <string>

namespace fullcycle::env {
namespace {

constexpr std::string_view kHighwayV0 = "highway-v0";
constexpr std::string_view kHighwayFastV0 = "highway-fast-v0";

// highway-env HighwayEnvFast.default_config overrides (SPEC section 1).
constexpr int kFastSimulationFrequency = 5;  // [Hz]
constexpr int kFastLanesCount = 3;
constexpr int kFastVehiclesCount = 20;
constexpr double kFastDuration = 30.0;  // [s]
constexpr double kFastEgoSpacing = 1.5;

// The observation columns, in the order of the Feature enum.
constexpr std::array<std::string_view, 8> kFeatureNames = {
    "presence", "x", "y", "vx", "vy", "heading", "cos_h", "sin_h",
};

// Shortest text that parses back to the same double ("20", "0.1", "-inf").
std::string Num(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::string Num(int value) { return std::to_string(value); }

std::string Join(const std::vector<std::string>& names) {
  std::string joined;
  for (const auto& name : names) joined += (joined.empty() ? "" : ", ") + name;
  return joined;
}

// Collects the key-path prefix and throws uniformly formatted errors.
class Checker {
 public:
  explicit Checker(std::string_view where) : where_(where) {}

  [[noreturn]] void Fail(std::string_view key, const std::string& problem) const {
    throw ConfigError(where_ + "." + std::string(key) + ": " + problem);
  }

  void Finite(std::string_view key, double value) const {
    if (!std::isfinite(value)) Fail(key, "must be a finite number, got " + Num(value));
  }
  void AtLeast(std::string_view key, int value, int low) const {
    if (value < low) Fail(key, "must be >= " + Num(low) + ", got " + Num(value));
  }
  // In [low, high]: the lower bound as AtLeast says it, the upper one with the whole range.
  void InRange(std::string_view key, int value, int low, int high) const {
    AtLeast(key, value, low);
    if (value > high) {
      Fail(key, "must be in [" + Num(low) + ", " + Num(high) + "], got " + Num(value));
    }
  }
  void Positive(std::string_view key, double value) const {
    Finite(key, value);
    if (!(value > 0.0)) Fail(key, "must be > 0, got " + Num(value));
  }
  void NonNegative(std::string_view key, double value) const {
    Finite(key, value);
    if (!(value >= 0.0)) Fail(key, "must be >= 0, got " + Num(value));
  }
  // A speed [m/s] within +-kMaxConfigSpeed: then every IDM acceleration is finite. Beyond it
  // they can overflow to infinities, and highway-env's MOBIL multiplies the followers' changes
  // of acceleration by POLITENESS = 0, which turns an infinity into NaN and lets a lane change
  // pass that the model (which drops those zero terms) refuses.
  void Speed(std::string_view key, double value) const {
    Finite(key, value);
    if (!(std::fabs(value) <= kMaxConfigSpeed)) {
      Fail(key, "must be within +-" + Num(kMaxConfigSpeed) + " m/s, got " + Num(value));
    }
  }
  // Finite, non-empty and strictly increasing.
  void StrictlyIncreasing(std::string_view key, const double* values, std::size_t count,
                          std::string_view shape) const {
    std::string list = "[";
    for (std::size_t i = 0; i < count; ++i) {
      if (i > 0) list += ", ";
      list += Num(values[i]);
    }
    list += "]";
    for (std::size_t i = 0; i < count; ++i) {
      if (!std::isfinite(values[i])) Fail(key, "must hold finite numbers, got " + list);
    }
    for (std::size_t i = 1; i < count; ++i) {
      if (!(values[i - 1] < values[i])) {
        Fail(key, "must be strictly increasing (" + std::string(shape) + "), got " + list);
      }
    }
  }

 private:
  std::string where_;
};

void ValidateObservation(const ObservationConfig& obs, const Checker& check) {
  check.InRange("observation.vehicles_count", obs.vehicles_count, kMinObservedVehicles,
                kMaxObservedVehicles);
  if (obs.features.empty()) {
    check.Fail("observation.features", "must list at least one of: " + Join(FeatureNames()));
  }
  std::array<bool, kFeatureNames.size()> seen{};
  for (const Feature feature : obs.features) {
    const auto index = static_cast<std::size_t>(feature);
    if (index >= kFeatureNames.size()) {
      check.Fail("observation.features", "unknown feature id " + std::to_string(index));
    }
    if (seen[index]) {
      check.Fail("observation.features",
                 "lists \"" + std::string(kFeatureNames[index]) + "\" more than once");
    }
    seen[index] = true;
  }
  if (obs.order != "sorted") {
    check.Fail("observation.order",
               "must be \"sorted\" (\"shuffled\" is not supported), got \"" + obs.order + "\"");
  }
}

void ValidateRewards(const HighwayConfig& config, const Checker& check) {
  check.Finite("collision_reward", config.collision_reward);
  check.Finite("right_lane_reward", config.right_lane_reward);
  check.Finite("high_speed_reward", config.high_speed_reward);
  check.StrictlyIncreasing("reward_speed_range", config.reward_speed_range.data(),
                           config.reward_speed_range.size(), "[low, high] with low < high");
  check.Finite("correct_act_reward", config.correct_act_reward);
  const bool reference = config.reward_function == RewardFunction::kReference;
  const double best =
      config.high_speed_reward + (reference ? config.correct_act_reward : config.right_lane_reward);
  const char* best_terms = reference ? "high_speed_reward + correct_act_reward"
                                     : "high_speed_reward + right_lane_reward";
  if (config.normalize_reward && best == config.collision_reward) {
    check.Fail("collision_reward",
               std::string("must differ from ") + best_terms + " (" + Num(best) +
                   ") when normalize_reward is true (the reward is rescaled by their "
                   "difference), got " +
                   Num(config.collision_reward));
  }
}

void ValidateModifiedConstants(const HighwayConfig& config, const Checker& check) {
  check.Positive("speed_limit", config.speed_limit);
  check.Speed("speed_limit", config.speed_limit);
  check.Speed("ego_initial_speed", config.ego_initial_speed);
  if (config.ego_target_speeds.empty()) {
    check.Fail("ego_target_speeds", "must list at least one speed");
  }
  check.StrictlyIncreasing("ego_target_speeds", config.ego_target_speeds.data(),
                           config.ego_target_speeds.size(), "each speed above the previous");
  for (const double speed : config.ego_target_speeds) check.Speed("ego_target_speeds", speed);
  check.Positive("ego_speed_tau", config.ego_speed_tau);
  check.Positive("ego_braking_factor", config.ego_braking_factor);
  if (config.traffic_spawn_speed) {
    check.NonNegative("traffic_spawn_speed", *config.traffic_spawn_speed);
    check.Speed("traffic_spawn_speed", *config.traffic_spawn_speed);
  }
  check.Finite("spawn_spacing_base", config.spawn_spacing_base);
}

}  // namespace

const std::vector<std::string>& RewardFunctionNames() {
  static const std::vector<std::string> names = {"highway_env", "reference"};
  return names;
}

std::string_view RewardFunctionName(RewardFunction function) {
  return RewardFunctionNames()[static_cast<std::size_t>(function)];
}

std::optional<RewardFunction> RewardFunctionFromName(std::string_view name) {
  const auto& names = RewardFunctionNames();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<RewardFunction>(i);
  }
  return std::nullopt;
}

const std::vector<std::string>& PresetNames() {
  static const std::vector<std::string> names = {std::string(kHighwayV0),
                                                 std::string(kHighwayFastV0)};
  return names;
}

HighwayConfig PresetConfig(std::string_view preset) {
  HighwayConfig config;
  if (preset == kHighwayV0) return config;
  if (preset == kHighwayFastV0) {
    config.simulation_frequency = kFastSimulationFrequency;
    config.lanes_count = kFastLanesCount;
    config.vehicles_count = kFastVehiclesCount;
    config.duration = kFastDuration;
    config.ego_spacing = kFastEgoSpacing;
    config.traffic_collisions = false;
    return config;
  }
  throw ConfigError("preset: unknown preset \"" + std::string(preset) +
                    "\"; valid presets: " + Join(PresetNames()));
}

void Validate(const HighwayConfig& config, std::string_view where) {
  const Checker check(where);
  check.InRange("lanes_count", config.lanes_count, 1, kMaxLanes);
  check.InRange("vehicles_count", config.vehicles_count, 0, kMaxVehicles);
  check.InRange("simulation_frequency", config.simulation_frequency, 1, kMaxSimulationFrequency);
  check.AtLeast("policy_frequency", config.policy_frequency, 1);
  if (config.policy_frequency > config.simulation_frequency) {
    check.Fail("policy_frequency", "must be <= simulation_frequency (" +
                                       Num(config.simulation_frequency) + "), got " +
                                       Num(config.policy_frequency));
  }
  check.Positive("duration", config.duration);
  if (config.duration > kMaxDuration) {
    check.Fail("duration",
               "must be in (0, " + Num(kMaxDuration) + "] s, got " + Num(config.duration));
  }
  check.Positive("ego_spacing", config.ego_spacing);
  check.Positive("vehicles_density", config.vehicles_density);
  if (config.initial_lane_id &&
      (*config.initial_lane_id < 0 || *config.initial_lane_id >= config.lanes_count)) {
    check.Fail("initial_lane_id", "must be null or a lane id in [0, " +
                                      Num(config.lanes_count - 1) + "] (lanes_count - 1), got " +
                                      Num(*config.initial_lane_id));
  }
  ValidateRewards(config, check);
  ValidateObservation(config.observation, check);
  ValidateModifiedConstants(config, check);
}

std::string_view FeatureName(Feature feature) {
  const auto index = static_cast<std::size_t>(feature);
  return index < kFeatureNames.size() ? kFeatureNames[index] : std::string_view("?");
}

std::optional<Feature> FeatureFromName(std::string_view name) {
  for (std::size_t i = 0; i < kFeatureNames.size(); ++i) {
    if (kFeatureNames[i] == name) return static_cast<Feature>(i);
  }
  return std::nullopt;
}

const std::vector<std::string>& FeatureNames() {
  static const std::vector<std::string> names(kFeatureNames.begin(), kFeatureNames.end());
  return names;
}

}  // namespace fullcycle::env
