// Configuration of the native highway model: highway-env 1.12.1 `highway-v0` / `highway-fast-v0`
// key names and defaults, plus the constants the FullCycle authors changed in their copy.
#pragma once

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fullcycle::env {

// Bad configuration: the message names the key path and the allowed values.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Columns of the Kinematics observation (highway-env `Vehicle.to_dict` keys).
enum class Feature { kPresence, kX, kY, kVx, kVy, kHeading, kCosH, kSinH };

// Which per-step reward the env returns (key `reward_function`).
enum class RewardFunction {
  kHighwayEnv,  // "highway_env": highway-env's own reward
  kReference,   // "reference": the FullCycle authors' reward (docs/authors-code.md §2.5)
};

// Kinematics observation settings (highway-env `KinematicObservation`).
struct ObservationConfig {
  int vehicles_count = 5;  // rows of the observation, the ego's row included
  std::vector<Feature> features = {Feature::kPresence, Feature::kX, Feature::kY, Feature::kVx,
                                   Feature::kVy};
  bool normalize = true;         // map x, y, vx, vy to [-1, 1] with the automatic ranges
  bool absolute = false;         // other rows in world coordinates instead of relative to the ego
  bool see_behind = false;       // also observe vehicles more than 10 m behind the ego
  bool clip = true;              // clip normalised values to [-1, 1]
  std::string order = "sorted";  // only "sorted" (by |dx| to the ego) is supported
};

// The simulation-relevant configuration of highway-v0 (defaults) and its presets.
struct HighwayConfig {
  int lanes_count = 4;                 // number of parallel lanes
  int vehicles_count = 50;             // traffic vehicles (the ego excluded)
  int simulation_frequency = 15;       // [Hz] integration rate
  int policy_frequency = 1;            // [Hz] decision rate
  double duration = 40.0;              // [s] truncation time
  double ego_spacing = 2.0;            // spacing factor of the ego spawn
  double vehicles_density = 1.0;       // traffic spacing factor is 1 / density
  std::optional<int> initial_lane_id;  // ego lane; empty = drawn at random
  double collision_reward = -1.0;      // reward weight of a crash
  double right_lane_reward = 0.1;      // reward weight of the (target) lane index
  double high_speed_reward = 0.4;      // reward weight of the scaled forward speed
  std::array<double, 2> reward_speed_range = {20.0, 30.0};  // [m/s] speed mapped to [0, 1]
  bool normalize_reward = true;  // affine rescale of the reward to [0, 1]
  // highway_env: highway-env's reward (collision, right lane, forward speed; on-road factor).
  // reference: the FullCycle authors' per-step reward (docs/authors-code.md §2.5): collision
  // (0 off-road) + high_speed_reward * scalar speed mapped by reward_speed_range +
  // correct_act_reward if the action is reasonable (no LANE_LEFT in the leftmost / LANE_RIGHT in
  // the rightmost target lane), rescaled from [collision_reward, high_speed_reward +
  // correct_act_reward] to [0, 1] when normalize_reward is true.
  RewardFunction reward_function = RewardFunction::kHighwayEnv;
  double correct_act_reward = 0.5;  // reference reward: weight of a reasonable action
  bool offroad_terminal = false;    // terminate when the ego leaves the road
  bool traffic_collisions = true;   // false: only pairs with the ego collide (highway-fast-v0)
  ObservationConfig observation;

  // Constants of upstream highway-env that the FullCycle authors changed
  // (docs/authors-code.md §3.3).
  double speed_limit = 30.0;                                   // [m/s] road speed limit
  double ego_initial_speed = 25.0;                             // [m/s] ego spawn speed
  std::vector<double> ego_target_speeds = {20.0, 25.0, 30.0};  // [m/s] MDPVehicle targets
  double ego_speed_tau = 0.6;       // [s] ego speed controller time constant (KP_A = 1/tau)
  double ego_braking_factor = 1.0;  // multiplies the ego's speed command when decelerating
  std::optional<double> traffic_spawn_speed;  // [m/s] fixed; empty = U(0.7, 0.8) * speed_limit
  double spawn_spacing_base = 12.0;           // [m] base gap of create_random (gap = base + speed)

  int FramesPerStep() const { return simulation_frequency / policy_frequency; }
};

// `reward_function` spellings: all of them in enum order, one's name, and the value of a name.
const std::vector<std::string>& RewardFunctionNames();
std::string_view RewardFunctionName(RewardFunction function);
std::optional<RewardFunction> RewardFunctionFromName(std::string_view name);

// The names of the presets, in a fixed order ("highway-v0", "highway-fast-v0").
const std::vector<std::string>& PresetNames();

// Defaults of a registered env id. Throws ConfigError naming the valid presets.
HighwayConfig PresetConfig(std::string_view preset);

// Upper bounds of the sizes a config sets. Far beyond any road highway-env models (the paper's
// has 5 lanes and 19 vehicles at 10 Hz), they keep a reset, a step and an observation bounded:
// at all of them at once a reset takes about 1 ms and a step 0.2 s.
inline constexpr int kMaxLanes = 20;
inline constexpr int kMaxVehicles = 1000;             // traffic vehicles
inline constexpr int kMaxSimulationFrequency = 1000;  // [Hz] frames per second
inline constexpr double kMaxDuration = 86400.0;       // [s] one day
inline constexpr int kMaxObservedVehicles = 1000;     // observation rows
// The fewest observation rows: one for the ego and one for a neighbour.
inline constexpr int kMinObservedVehicles = 2;
// The largest speed magnitude a config may set [m/s] (see Checker::Speed in config.cc).
inline constexpr double kMaxConfigSpeed = 1e6;

// Checks ranges and cross-field rules; throws ConfigError naming the key (prefixed by `where`).
void Validate(const HighwayConfig& config, std::string_view where = "env");

// Feature <-> highway-env key name ("presence", "x", "y", "vx", "vy", "heading", "cos_h", "sin_h").
std::string_view FeatureName(Feature feature);
std::optional<Feature> FeatureFromName(std::string_view name);
const std::vector<std::string>& FeatureNames();

}  // namespace fullcycle::env
