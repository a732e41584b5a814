// Trajectory records: snapshots of the native env and their JSON form (golden file schema).
#include "lib/trajectory_record.h"

#include <limits>
#include <stdexcept>
#include <string_view>

namespace fullcycle::lib {
namespace {

constexpr const char* kBitGenerator = "PCG64";

VehicleRecord MakeVehicleRecord(const env::HighwayEnv& env, const env::Vehicle& vehicle) {
  VehicleRecord record;
  record.is_ego = vehicle.kind == env::VehicleKind::kEgo;
  record.x = vehicle.x;
  record.y = vehicle.y;
  record.heading = vehicle.heading.angle();
  record.speed = vehicle.speed;
  record.lane = vehicle.lane;
  record.crashed = vehicle.crashed;
  record.on_road = env.OnRoad(vehicle);
  record.steering = vehicle.steering;
  record.acceleration = vehicle.acceleration;
  record.target_lane = vehicle.target_lane;
  record.target_speed = vehicle.target_speed;
  record.speed_index = vehicle.speed_index;
  record.delta = vehicle.delta;
  record.timer = vehicle.timer;
  record.obstacle = vehicle.kind == env::VehicleKind::kStatic;
  return record;
}

// Fills what reset and step records share: observation, info, clock and vehicles.
void FillCommon(const env::HighwayEnv& env, const std::vector<float>& obs, const env::Info& info,
                TrajectoryRecord& record) {
  const env::EnvSpec spec = env.Spec();
  const auto columns = static_cast<std::size_t>(spec.obs_features);
  record.obs.assign(static_cast<std::size_t>(spec.obs_rows), std::vector<double>(columns));
  for (std::size_t i = 0; i < obs.size() && columns > 0; ++i) {
    record.obs[i / columns][i % columns] = static_cast<double>(obs[i]);
  }
  record.info_speed = info.speed;
  record.info_crashed = info.crashed;
  record.rewards = info.rewards;
  const env::EnvState& state = env.state();
  record.time = state.time;
  record.sim_steps = state.sim_steps;
  record.ego = MakeVehicleRecord(env, state.vehicles.front());
  record.others.clear();
  for (std::size_t i = 1; i < state.vehicles.size(); ++i) {
    record.others.push_back(MakeVehicleRecord(env, state.vehicles[i]));
  }
}

Json VehicleToJson(const VehicleRecord& vehicle) {
  Json object = {{"x", vehicle.x},
                 {"y", vehicle.y},
                 {"heading", vehicle.heading},
                 {"speed", vehicle.speed},
                 {"lane", vehicle.lane},
                 {"crashed", vehicle.crashed},
                 {"on_road", vehicle.on_road},
                 {"steering", vehicle.steering},
                 {"acceleration", vehicle.acceleration},
                 {"target_lane", vehicle.target_lane},
                 {"target_speed", vehicle.target_speed}};
  if (vehicle.is_ego) {
    object["speed_index"] = vehicle.speed_index;
  } else {
    object["delta"] = vehicle.delta;
    object["timer"] = vehicle.timer;
    if (vehicle.obstacle) object["obstacle"] = true;
  }
  return object;
}

Json RewardsToJson(const env::RewardTerms& terms) {
  return {{"collision_reward", terms.collision},
          {"right_lane_reward", terms.right_lane},
          {"high_speed_reward", terms.high_speed},
          {"on_road_reward", terms.on_road}};
}

Json AgentToJson(const AgentDecision& agent) {
  return {{"q_values", agent.q_values},
          {"greedy_action", agent.greedy_action},
          {"clean_action", agent.clean_action},
          {"perturbation", agent.perturbation}};
}

Json RngToJson(const env::NumpyRngState& state) {
  return {
      {"bit_generator", kBitGenerator},
      {"state",
       {{"state", env::Uint128ToString(state.state)}, {"inc", env::Uint128ToString(state.inc)}}},
      {"has_uint32", state.has_uint32 ? 1 : 0},
      {"uinteger", std::to_string(state.uinteger)}};
}

// The longest scalar Describe quotes whole [characters].
constexpr std::size_t kMaxDescribed = 60;

// A short description of a JSON value for messages: its text if a scalar (cut), else its type.
std::string Describe(const Json& value) {
  if (value.is_object()) return "an object";
  if (value.is_array()) return "a list";
  std::string text = value.dump(-1, ' ', true);
  if (text.size() > kMaxDescribed) text = text.substr(0, kMaxDescribed) + "...";
  return text;
}

// Typed access to a JSON object's members; messages read "<where>: <key.path>: <problem>".
class JsonFields {
 public:
  JsonFields(const Json& object, std::string where, std::string path = "")
      : object_(object), where_(std::move(where)), path_(std::move(path)) {
    if (!object_.is_object()) Fail("expected an object");
  }

  const Json& Get(std::string_view key) const {
    const auto it = object_.find(key);
    if (it == object_.end()) FailKey(key, "missing");
    return *it;
  }
  bool Has(std::string_view key) const { return object_.contains(key); }
  JsonFields Object(std::string_view key) const { return {Get(key), where_, Path(key)}; }
  double Double(std::string_view key) const {
    const Json& value = Get(key);
    if (!value.is_number()) FailKey(key, "expected a number, got " + Describe(value));
    return value.get<double>();
  }
  std::int64_t Int(std::string_view key) const {
    return IntIn(key, std::numeric_limits<std::int64_t>::min(),
                 std::numeric_limits<std::int64_t>::max());
  }
  int SmallInt(std::string_view key) const {
    return static_cast<int>(
        IntIn(key, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
  }
  bool Bool(std::string_view key) const {
    const Json& value = Get(key);
    if (!value.is_boolean()) FailKey(key, "expected true or false, got " + Describe(value));
    return value.get<bool>();
  }
  std::string String(std::string_view key) const {
    const Json& value = Get(key);
    if (!value.is_string()) FailKey(key, "expected a string, got " + Describe(value));
    return value.get<std::string>();
  }
  std::string Path(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  [[noreturn]] void Fail(const std::string& problem) const {
    throw std::runtime_error(where_ + ": " + (path_.empty() ? "" : path_ + ": ") + problem);
  }
  [[noreturn]] void FailKey(std::string_view key, const std::string& problem) const {
    throw std::runtime_error(where_ + ": " + Path(key) + ": " + problem);
  }

 private:
  // An integer in [low, high] (an unsigned one beyond int64 is out of range too).
  std::int64_t IntIn(std::string_view key, std::int64_t low, std::int64_t high) const {
    const Json& value = Get(key);
    if (!value.is_number_integer()) FailKey(key, "expected an integer, got " + Describe(value));
    const bool too_big =
        value.is_number_unsigned() && value.get<std::uint64_t>() > static_cast<std::uint64_t>(high);
    if (too_big || value.get<std::int64_t>() < low || value.get<std::int64_t>() > high) {
      FailKey(key, "must be an integer in [" + std::to_string(low) + ", " + std::to_string(high) +
                       "], got " + Describe(value));
    }
    return value.get<std::int64_t>();
  }

  const Json& object_;
  std::string where_;
  std::string path_;
};

VehicleRecord VehicleFromJson(const Json& object, const std::string& where, const std::string& path,
                              bool is_ego) {
  const JsonFields fields(object, where, path);
  VehicleRecord vehicle;
  vehicle.is_ego = is_ego;
  vehicle.x = fields.Double("x");
  vehicle.y = fields.Double("y");
  vehicle.heading = fields.Double("heading");
  vehicle.speed = fields.Double("speed");
  vehicle.lane = fields.SmallInt("lane");
  vehicle.crashed = fields.Bool("crashed");
  vehicle.on_road = fields.Bool("on_road");
  vehicle.steering = fields.Double("steering");
  vehicle.acceleration = fields.Double("acceleration");
  vehicle.target_lane = fields.SmallInt("target_lane");
  vehicle.target_speed = fields.Double("target_speed");
  if (is_ego) {
    vehicle.speed_index = fields.SmallInt("speed_index");
  } else {
    vehicle.delta = fields.Double("delta");
    vehicle.timer = fields.Double("timer");
    vehicle.obstacle = fields.Has("obstacle") && fields.Bool("obstacle");
  }
  return vehicle;
}

// The numbers of `list`, the value at `key` or a row of it (`expected`: the message if it is
// not a list).
std::vector<double> NumbersFromJson(const JsonFields& fields, std::string_view key,
                                    const Json& list, const char* expected) {
  if (!list.is_array()) fields.FailKey(key, expected);
  std::vector<double> values;
  for (const auto& value : list) {
    if (!value.is_number()) fields.FailKey(key, "expected numbers, got " + Describe(value));
    values.push_back(value.get<double>());
  }
  return values;
}

// A matrix (a list of rows of numbers) at `key`, e.g. "obs".
std::vector<std::vector<double>> MatrixFromJson(const JsonFields& fields, std::string_view key) {
  const Json& matrix = fields.Get(key);
  if (!matrix.is_array()) fields.FailKey(key, "expected a list of rows");
  std::vector<std::vector<double>> rows;
  for (const auto& row : matrix) {
    rows.push_back(NumbersFromJson(fields, key, row, "expected a list of rows"));
  }
  return rows;
}

AgentDecision AgentFromJson(const JsonFields& fields) {
  AgentDecision agent;
  agent.q_values = NumbersFromJson(fields, "q_values", fields.Get("q_values"), "expected a list");
  agent.greedy_action = fields.SmallInt("greedy_action");
  agent.clean_action = fields.SmallInt("clean_action");
  agent.perturbation = MatrixFromJson(fields, "perturbation");
  return agent;
}

env::NumpyRngState RngFromJson(const JsonFields& fields) {
  env::NumpyRngState state;
  const JsonFields words = fields.Object("state");
  try {
    state.state = env::Uint128FromString(words.String("state"));
    state.inc = env::Uint128FromString(words.String("inc"));
    const env::Uint128 uinteger = env::Uint128FromString(fields.String("uinteger"));
    if (uinteger > 0xffffffffU) throw std::invalid_argument("uinteger exceeds 32 bits");
    state.uinteger = static_cast<std::uint32_t>(uinteger);
  } catch (const std::invalid_argument& error) {
    fields.Fail(std::string("bad PCG64 state: ") + error.what());
  }
  state.has_uint32 = fields.Int("has_uint32") != 0;
  return state;
}

}  // namespace

TrajectoryRecord MakeResetRecord(const env::HighwayEnv& env, const env::ResetResult& result,
                                 int episode, bool seeded) {
  TrajectoryRecord record;
  record.type = RecordType::kReset;
  record.episode = episode;
  record.t = 0;
  record.seeded = seeded;
  FillCommon(env, result.obs, result.info, record);
  record.rng_state = env.state().rng.state();
  return record;
}

TrajectoryRecord MakeStepRecord(const env::HighwayEnv& env, const env::StepResult& result,
                                int episode, int t, int action) {
  TrajectoryRecord record;
  record.type = RecordType::kStep;
  record.episode = episode;
  record.t = t;
  record.action = action;
  record.reward = result.reward;
  record.terminated = result.terminated;
  record.truncated = result.truncated;
  record.info_action = result.info.action;
  FillCommon(env, result.obs, result.info, record);
  return record;
}

Json RecordToJson(const TrajectoryRecord& record) {
  const bool reset = record.type == RecordType::kReset;
  Json object = Json::object();
  object["type"] = reset ? "reset" : "step";
  object["episode"] = record.episode;
  if (reset) object["seeded"] = record.seeded;
  object["t"] = record.t;
  if (!reset) object["action"] = record.action;
  object["obs"] = record.obs;
  if (!reset) {
    object["reward"] = record.reward;
    if (record.clean_reward) object["clean_reward"] = *record.clean_reward;
    object["terminated"] = record.terminated;
    object["truncated"] = record.truncated;
  }
  Json info = {{"speed", record.info_speed}, {"crashed", record.info_crashed}};
  if (!reset) info["action"] = record.info_action;
  info["rewards"] = RewardsToJson(record.rewards);
  object["info"] = std::move(info);
  if (reset) object["rng_state_after_reset"] = RngToJson(record.rng_state);
  object["time"] = record.time;
  object["sim_steps"] = record.sim_steps;
  object["ego"] = VehicleToJson(record.ego);
  Json others = Json::array();
  for (const auto& vehicle : record.others) others.push_back(VehicleToJson(vehicle));
  object["others"] = std::move(others);
  if (!reset && record.agent) object["agent"] = AgentToJson(*record.agent);
  return object;
}

TrajectoryRecord RecordFromJson(const Json& object, const std::string& where) {
  const JsonFields fields(object, where);
  TrajectoryRecord record;
  const std::string type = fields.String("type");
  if (type != "reset" && type != "step") {
    fields.FailKey("type", "expected \"reset\" or \"step\", got \"" + type + "\"");
  }
  record.type = type == "reset" ? RecordType::kReset : RecordType::kStep;
  const bool reset = record.type == RecordType::kReset;
  record.episode = fields.SmallInt("episode");
  record.t = fields.SmallInt("t");
  record.obs = MatrixFromJson(fields, "obs");
  const JsonFields info = fields.Object("info");
  record.info_speed = info.Double("speed");
  record.info_crashed = info.Bool("crashed");
  const JsonFields rewards = info.Object("rewards");
  record.rewards.collision = rewards.Double("collision_reward");
  record.rewards.right_lane = rewards.Double("right_lane_reward");
  record.rewards.high_speed = rewards.Double("high_speed_reward");
  record.rewards.on_road = rewards.Double("on_road_reward");
  if (reset) {
    record.seeded = fields.Bool("seeded");
    record.rng_state = RngFromJson(fields.Object("rng_state_after_reset"));
  } else {
    record.action = fields.SmallInt("action");
    record.reward = fields.Double("reward");
    if (fields.Has("clean_reward")) record.clean_reward = fields.Double("clean_reward");
    record.terminated = fields.Bool("terminated");
    record.truncated = fields.Bool("truncated");
    record.info_action = info.SmallInt("action");
  }
  record.time = fields.Double("time");
  record.sim_steps = fields.Int("sim_steps");
  record.ego = VehicleFromJson(fields.Get("ego"), where, "ego", true);
  const Json& others = fields.Get("others");
  if (!others.is_array()) fields.FailKey("others", "expected a list");
  for (std::size_t i = 0; i < others.size(); ++i) {
    record.others.push_back(
        VehicleFromJson(others[i], where, "others[" + std::to_string(i) + "]", false));
  }
  if (!reset && fields.Has("agent")) record.agent = AgentFromJson(fields.Object("agent"));
  return record;
}

}  // namespace fullcycle::lib
