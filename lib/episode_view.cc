// Trajectory records -> the viewer's compact episode data.
#include "lib/episode_view.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <system_error>

#include "env/config.h"
#include "env/road.h"
#include "env/vehicle.h"

namespace fullcycle::lib {
namespace {

namespace fs = std::filesystem;

constexpr int kFormat = 1;          // the data layout the page's script reads
constexpr int kMaxViewLanes = 100;  // more lanes than this in a header: not believed

// What a file's header says of its episodes (with highway-env's defaults where it is silent).
struct FileInfo {
  std::string file;
  Json generator = nullptr;
  Json config_name = nullptr;
  std::string attacks;  // attack types, comma-separated
  int lanes = env::HighwayConfig{}.lanes_count;
  Json features = Json::array();
  Json action_names = Json::array();
};

// object[key] if `object` is an object with that key, else null.
const Json* Member(const Json* object, const char* key) {
  if (object == nullptr || !object->is_object()) return nullptr;
  const auto it = object->find(key);
  return it != object->end() ? &*it : nullptr;
}

// object[key] if it is an object, else null.
const Json* ObjectAt(const Json* object, const char* key) {
  const Json* member = Member(object, key);
  return member && member->is_object() ? member : nullptr;
}

Json FeatureNames(const Json* config) {
  const Json* features = Member(ObjectAt(config, "observation"), "features");
  if (features && features->is_array()) return *features;
  Json names = Json::array();
  for (const env::Feature feature : env::ObservationConfig{}.features) {
    names.push_back(std::string(env::FeatureName(feature)));
  }
  return names;
}

// header.action_names ({"0": "LANE_LEFT", ...}) as a list; ids where a name is missing.
Json ActionNames(const Json& header) {
  const Json* names = ObjectAt(&header, "action_names");
  Json list = Json::array();
  for (int a = 0; a < env::kNumActions; ++a) {
    const std::string id = std::to_string(a);
    const Json* name = Member(names, id.c_str());
    list.push_back(name && name->is_string() ? *name : Json(id));
  }
  return list;
}

std::string AttackTypes(const Json* recording) {
  const Json* attacks = Member(recording, "attacks");
  if (!attacks || !attacks->is_array()) return "";
  std::string types;
  for (const auto& attack : *attacks) {
    const Json* type = Member(&attack, "type");
    if (type && type->is_string()) types += (types.empty() ? "" : ", ") + type->get<std::string>();
  }
  return types;
}

// A scalar member as it is (a string, say), or null.
Json ScalarAt(const Json* object, const char* key) {
  const Json* member = Member(object, key);
  return member && member->is_primitive() ? *member : Json(nullptr);
}

FileInfo ReadFileInfo(const std::string& file, const Json& header) {
  FileInfo info;
  info.file = file;
  info.generator = ScalarAt(&header, "generator");
  const Json* recording = ObjectAt(&header, "recording");
  info.config_name = ScalarAt(recording, "config");
  // An agent's recording lists its run's attacks, a replay (fullcycle-sim) its env attacks.
  info.attacks = AttackTypes(recording ? recording : ObjectAt(&header, "replay"));
  const Json* config = ObjectAt(&header, "config");
  const Json* lanes = Member(config, "lanes_count");
  if (lanes && lanes->is_number_integer() && *lanes >= 1 && *lanes <= kMaxViewLanes) {
    info.lanes = lanes->get<int>();
  }
  info.features = FeatureNames(config);
  info.action_names = ActionNames(header);
  return info;
}

Json VehicleJson(const VehicleRecord& vehicle) {
  const int flags = (vehicle.crashed ? kViewCrashed : 0) | (vehicle.obstacle ? kViewObstacle : 0) |
                    (vehicle.on_road ? 0 : kViewOffRoad);
  return Json::array({RoundedNumber(vehicle.x, kViewPositionDecimals),
                      RoundedNumber(vehicle.y, kViewPositionDecimals),
                      RoundedNumber(vehicle.heading, kViewAngleDecimals), flags});
}

Json RoundedList(const std::vector<double>& values) {
  Json list = Json::array();
  for (const double value : values) list.push_back(RoundedNumber(value, kViewValueDecimals));
  return list;
}

// The perturbation's rows, or null when every entry rounds to zero.
Json PerturbationJson(const std::vector<std::vector<double>>& rows) {
  Json out = Json::array();
  bool any = false;
  for (const auto& row : rows) {
    out.push_back(RoundedList(row));
    for (const auto& value : out.back()) any = any || value != 0;
  }
  return any ? out : Json(nullptr);
}

void AddAgent(const AgentDecision& agent, Json& frame) {
  frame["q"] = RoundedList(agent.q_values);
  frame["g"] = agent.greedy_action;
  frame["c"] = agent.clean_action;
  Json perturbation = PerturbationJson(agent.perturbation);
  if (!perturbation.is_null()) frame["p"] = std::move(perturbation);
}

Json FrameJson(const TrajectoryRecord& record) {
  Json frame = {{"t", record.t},
                {"e", VehicleJson(record.ego)},
                {"s", RoundedNumber(record.info_speed, kViewValueDecimals)}};
  Json others = Json::array();
  for (const auto& vehicle : record.others) others.push_back(VehicleJson(vehicle));
  frame["o"] = std::move(others);
  if (record.type == RecordType::kReset) return frame;
  frame["a"] = record.action;
  frame["r"] = RoundedNumber(record.reward, kViewValueDecimals);
  frame["f"] = (record.terminated ? kViewTerminated : 0) | (record.truncated ? kViewTruncated : 0);
  if (record.clean_reward) frame["cr"] = RoundedNumber(*record.clean_reward, kViewValueDecimals);
  if (record.agent) AddAgent(*record.agent, frame);
  return frame;
}

Json NewEpisode(const FileInfo& info, const TrajectoryRecord& reset) {
  return {{"file", info.file},
          {"episode", reset.episode},
          {"generator", info.generator},
          {"config", info.config_name},
          {"attacks", info.attacks},
          {"lanes", info.lanes},
          {"features", info.features},
          {"action_names", info.action_names},
          {"steps", 0},
          {"return", 0},
          {"crashed", false},
          {"obstacles", 0},
          {"agent", false},
          {"frames", Json::array()}};
}

// Folds a step record into its episode's summary (steps, return, crash, obstacles, agent data).
void Summarise(const TrajectoryRecord& record, double& episode_return, Json& episode) {
  if (record.type == RecordType::kStep) {
    episode["steps"] = episode["steps"].get<int>() + 1;
    episode_return += record.reward;
    episode["return"] = RoundedNumber(episode_return, kViewValueDecimals);
    if (record.agent) episode["agent"] = true;
  }
  if (record.ego.crashed) episode["crashed"] = true;
  const auto obstacles = std::count_if(record.others.begin(), record.others.end(),
                                       [](const VehicleRecord& v) { return v.obstacle; });
  episode["obstacles"] =
      std::max(episode["obstacles"].get<std::int64_t>(), static_cast<std::int64_t>(obstacles));
}

}  // namespace

Json RoundedNumber(double value, int decimals) {
  if (!std::isfinite(value)) return nullptr;
  const double scale = std::pow(10.0, decimals);
  const double rounded = std::round(value * scale);
  if (rounded == 0.0) return 0;
  if (std::abs(rounded) < 9.0e15 && std::fmod(rounded, scale) == 0.0) {
    return static_cast<std::int64_t>(rounded / scale);
  }
  return rounded / scale;
}

ViewData::ViewData() {
  data_ = {{"format", kFormat},
           {"road",
            {{"lane_width", env::kLaneWidth},
             {"vehicle_length", env::kVehicleLength},
             {"vehicle_width", env::kVehicleWidth}}},
           {"episodes", Json::array()}};
}

void ViewData::AddFile(const std::string& file, const TrajectoryLines& lines) {
  const FileInfo info = ReadFileInfo(file, lines.header);
  Json* episode = nullptr;
  double episode_return = 0.0;
  for (std::size_t i = 0; i < lines.records.size(); ++i) {
    const TrajectoryRecord& record = lines.records[i];
    if (record.type == RecordType::kReset) {
      data_["episodes"].push_back(NewEpisode(info, record));
      episode = &data_["episodes"].back();
      episode_return = 0.0;
    } else if (episode == nullptr || (*episode)["episode"] != record.episode) {
      throw TrajectoryFileError(file + ": record " + std::to_string(i + 1) + " (step, episode " +
                                std::to_string(record.episode) + ", t " + std::to_string(record.t) +
                                ") is not after its episode's reset");
    }
    Summarise(record, episode_return, *episode);
    (*episode)["frames"].push_back(FrameJson(record));
  }
}

std::vector<std::string> ExpandViewPaths(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const std::string& path : paths) {
    std::error_code error;
    if (!fs::is_directory(path, error)) {
      if (!fs::exists(path, error)) throw TrajectoryFileError(path + ": no such file");
      files.push_back(path);
      continue;
    }
    std::vector<std::string> found;
    for (const auto& entry : fs::directory_iterator(path, error)) {
      if (entry.path().extension() == ".jsonl") found.push_back(entry.path().string());
    }
    if (found.empty()) throw TrajectoryFileError(path + ": a directory without *.jsonl files");
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

ViewData ReadViewData(const std::vector<std::string>& files) {
  ViewData data;
  for (const std::string& file : files) data.AddFile(file, ReadTrajectoryLines(file));
  return data;
}

}  // namespace fullcycle::lib
