// highway-env 1.12.1 HighwayEnv: scene generation (create_random), the simulation loop, reward,
// termination, truncation and info.
#include "env/highway_env.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "env/collision.h"
#include "env/dynamics.h"
#include "env/idm.h"
#include "env/math_util.h"
#include "env/neighbours.h"
#include "env/observation.h"
#include "env/state_io.h"

namespace fullcycle::env {
namespace {

static_assert(Road::kStraight, "SpawnX: the front-most vehicle is the one of largest x");

constexpr double kSpawnJitterLow = 0.9;  // create_random offset factor range
constexpr double kSpawnJitterHigh = 1.1;
constexpr double kSpawnSpeedLow = 0.7;  // traffic spawn speed range, fraction of the limit
constexpr double kSpawnSpeedHigh = 0.8;
constexpr double kSpawnDecay = -5.0 / 40.0;  // exp(-5/40 * lanes) of the spawn offset

EgoParams MakeEgoParams(const HighwayConfig& config) {
  EgoParams params;
  params.target_speeds = config.ego_target_speeds;
  params.kp_a = 1.0 / config.ego_speed_tau;
  params.braking_factor = config.ego_braking_factor;
  return params;
}

}  // namespace

HighwayEnv::HighwayEnv(HighwayConfig config) : config_(std::move(config)) {
  Validate(config_);
  road_.lanes_count = config_.lanes_count;
  road_.speed_limit = config_.speed_limit;
  ego_params_ = MakeEgoParams(config_);
}

bool HighwayEnv::OnRoad(const Vehicle& vehicle) const {
  return Road::OnLane(vehicle.x, vehicle.y, vehicle.lane, 0.0);
}

EnvSpec HighwayEnv::Spec() const {
  EnvSpec spec;
  spec.obs_rows = config_.observation.vehicles_count;
  spec.obs_features = static_cast<int>(config_.observation.features.size());
  KinematicsBounds(config_.observation, spec.obs_low, spec.obs_high);
  return spec;
}

double HighwayEnv::SpawnX(double speed, double spacing) {
  // Vehicle.create_random: ahead of the front-most vehicle on the road (any lane), by a
  // jittered offset.
  const double default_spacing = config_.spawn_spacing_base + 1.0 * speed;
  const double offset = spacing * default_spacing * std::exp(kSpawnDecay * road_.lanes_count);
  double x0 = 3 * offset;
  if (!state_.vehicles.empty()) {
    x0 = state_.vehicles.front().x;
    for (const Vehicle& v : state_.vehicles) x0 = v.x > x0 ? v.x : x0;
  }
  return x0 + offset * state_.rng.Uniform(kSpawnJitterLow, kSpawnJitterHigh);
}

void HighwayEnv::SpawnVehicles() {
  NumpyRng& rng = state_.rng;
  state_.vehicles.clear();
  state_.vehicles.reserve(static_cast<std::size_t>(config_.vehicles_count) + 1);

  // The ego: create_random(speed=ego_initial_speed, lane_id=initial_lane_id, ego_spacing).
  Vehicle ego;
  ego.kind = VehicleKind::kEgo;
  ego.lane = config_.initial_lane_id ? *config_.initial_lane_id
                                     : static_cast<int>(rng.Integers(road_.lanes_count));
  ego.speed = config_.ego_initial_speed;
  ego.x = SpawnX(ego.speed, config_.ego_spacing);
  ego.y = Road::LaneCenter(ego.lane);
  ego.lane = road_.ClosestLane(ego.x, ego.y, ego.heading.angle());
  ego.target_lane = ego.lane;
  ego.target_speed = ego.speed;
  ego.speed_index = SpeedToIndex(ego.target_speed, ego_params_.target_speeds);
  ego.target_speed = ego_params_.target_speeds[static_cast<std::size_t>(ego.speed_index)];
  state_.vehicles.push_back(ego);

  // Traffic: create_random(spacing = 1 / vehicles_density), then randomize_behavior.
  const double spacing = 1 / config_.vehicles_density;
  for (int k = 0; k < config_.vehicles_count; ++k) {
    Vehicle v;
    v.kind = VehicleKind::kIdm;
    v.lane = static_cast<int>(rng.Integers(road_.lanes_count));
    v.speed = config_.traffic_spawn_speed ? *config_.traffic_spawn_speed
                                          : rng.Uniform(kSpawnSpeedLow * road_.speed_limit,
                                                        kSpawnSpeedHigh * road_.speed_limit);
    v.x = SpawnX(v.speed, spacing);
    v.y = Road::LaneCenter(v.lane);
    v.lane = road_.ClosestLane(v.x, v.y, v.heading.angle());
    v.target_lane = v.lane;
    v.target_speed = v.speed;
    v.timer = PyMod((v.x + v.y) * kPi, kLaneChangeDelay);
    v.delta = rng.Uniform(kIdmDeltaLow, kIdmDeltaHigh);
    v.check_collisions = config_.traffic_collisions;
    state_.vehicles.push_back(v);
  }
}

ResetResult HighwayEnv::Reset(std::optional<std::uint64_t> seed) {
  if (seed) state_.rng.Seed(*seed);
  state_.time = 0.0;
  state_.sim_steps = 0;
  state_.episode_started = true;
  SpawnVehicles();
  caches_.Invalidate();
  caches_.lanes_current = true;  // SpawnVehicles gives every vehicle its closest lane
  ResetResult result;
  result.obs = Observe();
  result.info = MakeInfo(-1);
  return result;
}

#ifdef FULLCYCLE_DEBUG_CHECKS  // only FULLCYCLE_DCHECK calls them
bool HighwayEnv::HeadingsMatch() const {
  for (const Vehicle& v : state_.vehicles) {
    if (!v.heading.CacheMatches()) return false;
  }
  return true;
}

bool HighwayEnv::LanesMatch() const {
  for (const Vehicle& v : state_.vehicles) {
    if (v.IsControlled() && v.lane != road_.ClosestLane(v.x, v.y, v.heading.angle())) return false;
  }
  return true;
}

bool HighwayEnv::XOrderMatches() const {
  XOrder sorted = caches_.x_order;
  SortByX(state_.vehicles, sorted);
  const XOrder& kept = caches_.x_order;
  if (sorted.index != kept.index || sorted.has_ties != kept.has_ties ||
      sorted.max_speed != kept.max_speed || sorted.x.size() != kept.x.size()) {
    return false;
  }
  for (std::size_t k = 0; k < kept.x.size(); ++k) {
    if (!EqualOrBothNan(sorted.x[k], kept.x[k])) return false;
  }
  return true;
}

bool HighwayEnv::LaneIndexMatches() const {
  LaneIndex rebuilt;
  rebuilt.Build(state_.vehicles, caches_.x_order, road_.lanes_count);
  return caches_.lane_index.HoldsRowsOf(rebuilt);
}
#endif

void HighwayEnv::SimulateFrame(bool first_frame, int action) {
  std::vector<Vehicle>& vehicles = state_.vehicles;
  FULLCYCLE_DCHECK(HeadingsMatch());
  FULLCYCLE_DCHECK(!caches_.lanes_current || LanesMatch());
  FULLCYCLE_DCHECK(!caches_.x_order_current || XOrderMatches());
  FULLCYCLE_DCHECK(!caches_.lane_index_current || LaneIndexMatches());
  if (first_frame) ApplyMetaAction(vehicles.front(), action, road_, ego_params_);
  // Road.act: every vehicle decides in road order; positions do not change meanwhile.
  if (!caches_.x_order_current) SortByX(vehicles, caches_.x_order);
  if (!caches_.lane_index_current) {
    caches_.lane_index.Build(vehicles, caches_.x_order, road_.lanes_count);
  }
  // The ego acts first in road order, but no traffic decision reads what its control writes
  // (steering, acceleration), nor does its control read what traffic decides: it runs last.
  const double dt = 1.0 / config_.simulation_frequency;
  ActTraffic(vehicles, road_, caches_.lane_index, dt, traffic_);
  // The road's one ego is its first vehicle (SpawnVehicles puts it there, RemoveVehicle keeps it).
  if (vehicles.front().kind == VehicleKind::kEgo) EgoControl(vehicles.front(), ego_params_);
  // Road.step: every vehicle moves, then all pairs are tested for collisions.
  bool same_lane_rows = true;
  for (Vehicle& v : vehicles) same_lane_rows &= KinematicStep(v, dt, road_, caches_.lanes_current);
  caches_.lanes_current = true;
  SortByX(vehicles, caches_.x_order);
  caches_.x_order_current = true;
  // The rows keep their members and order (the neighbour search reads x off the vehicles). With
  // equal x's, rare, Build runs again for its tie flags (a flag left set from an earlier tie only
  // sends Find the careful way, same result).
  caches_.lane_index_current =
      same_lane_rows && !caches_.x_order.moved && !caches_.x_order.has_ties;
  HandleCollisions(vehicles, caches_.x_order, dt, collisions_);
  ++state_.sim_steps;
}

void HighwayEnv::SaveCarriedState(StateWriter& out) const {
  out.PutRng(state_.rng.state());
  out.Put(state_.episode_started ? 1 : 0);
}

void HighwayEnv::LoadCarriedState(StateReader& in) {
  state_.rng.set_state(in.GetRng());
  state_.episode_started = in.GetBool();
}

StepResult HighwayEnv::Step(int action) {
  if (action < 0 || action >= kNumActions) {
    throw std::out_of_range("action " + std::to_string(action) + " is outside 0..4");
  }
  if (!state_.episode_started) throw std::logic_error("HighwayEnv::Step before Reset");
  const int target_lane_before = state_.vehicles.front().target_lane;
  state_.time += 1.0 / config_.policy_frequency;
  const int frames = config_.FramesPerStep();
  for (int frame = 0; frame < frames; ++frame) {
    SimulateFrame(state_.sim_steps % frames == 0, action);
  }
  StepResult result;
  result.obs = Observe();
  result.info = MakeInfo(action);
  result.reward = config_.reward_function == RewardFunction::kReference
                      ? ComputeReferenceReward(result.info, target_lane_before)
                      : ComputeReward(result.info.rewards);
  result.clean_reward = result.reward;
  const Vehicle& ego = state_.vehicles.front();
  result.terminated = ego.crashed || (config_.offroad_terminal && !OnRoad(ego));
  result.truncated = state_.time >= config_.duration;
  return result;
}

std::vector<float> HighwayEnv::Observe() const {
  std::vector<float> obs(static_cast<std::size_t>(Spec().ObsSize()));
  ObserveKinematics(state_.vehicles, config_.observation, road_.lanes_count, obs.data());
  return obs;
}

RewardTerms HighwayEnv::ComputeRewardTerms() const {
  const Vehicle& ego = state_.vehicles.front();
  RewardTerms terms;
  terms.collision = ego.crashed ? 1.0 : 0.0;
  const int n = road_.lanes_count;
  terms.right_lane =
      static_cast<double>(ego.target_lane) / static_cast<double>(n - 1 > 1 ? n - 1 : 1);
  const double forward_speed = ego.speed * ego.heading.cos();
  const double scaled =
      Lmap(forward_speed, config_.reward_speed_range[0], config_.reward_speed_range[1], 0.0, 1.0);
  terms.high_speed = Clip(scaled, 0.0, 1.0);
  terms.on_road = OnRoad(ego) ? 1.0 : 0.0;
  return terms;
}

double HighwayEnv::ComputeReward(const RewardTerms& terms) const {
  // sum(config.get(name, 0) * term) in dict order; on_road_reward is not a config key (weight 0).
  double reward = 0.0 + config_.collision_reward * terms.collision;
  reward += config_.right_lane_reward * terms.right_lane;
  reward += config_.high_speed_reward * terms.high_speed;
  reward += 0.0 * terms.on_road;
  if (config_.normalize_reward) {
    reward = Lmap(reward, config_.collision_reward,
                  config_.high_speed_reward + config_.right_lane_reward, 0.0, 1.0);
  }
  return reward * terms.on_road;
}

double HighwayEnv::ComputeReferenceReward(const Info& info, int target_lane_before) const {
  // r_env: the crash penalty, 0 off the road; then the scalar (not forward) speed term.
  double reward = config_.collision_reward * info.rewards.collision * info.rewards.on_road;
  const double scaled =
      Lmap(info.speed, config_.reward_speed_range[0], config_.reward_speed_range[1], 0.0, 1.0);
  reward += config_.high_speed_reward * Clip(scaled, 0.0, 1.0);
  if (IsReasonableLaneAction(info.action, target_lane_before, road_.lanes_count)) {
    reward += config_.correct_act_reward;
  }
  if (config_.normalize_reward) {
    reward = Lmap(reward, config_.collision_reward,
                  config_.high_speed_reward + config_.correct_act_reward, 0.0, 1.0);
  }
  return reward;
}

Info HighwayEnv::MakeInfo(int action) const {
  const Vehicle& ego = state_.vehicles.front();
  Info info;
  info.speed = ego.speed;
  info.crashed = ego.crashed;
  info.action = action;
  info.rewards = ComputeRewardTerms();
  info.target_lane = ego.target_lane;
  info.lanes_count = road_.lanes_count;
  return info;
}

void HighwayEnv::AddStaticVehicle(double x, int lane) {
  if (lane < 0 || lane >= road_.lanes_count) throw std::out_of_range("AddStaticVehicle: bad lane");
  Vehicle v;
  v.kind = VehicleKind::kStatic;
  v.x = x;
  v.y = Road::LaneCenter(lane);
  v.lane = v.target_lane = lane;
  state_.vehicles.push_back(v);
  caches_.Invalidate();
}

void HighwayEnv::RemoveVehicle(std::size_t index) {
  if (index == 0 || index >= state_.vehicles.size()) {
    throw std::out_of_range("RemoveVehicle: bad index");
  }
  state_.vehicles.erase(state_.vehicles.begin() + static_cast<std::ptrdiff_t>(index));
  caches_.Invalidate();
}

}  // namespace fullcycle::env
