// The viewer's library: the recording fields of trajectory records round-trip, the page's data
// summarises episodes as the records say, the embedded data cannot end its <script> element,
// and a page of 1,000 episodes stays small. Links fullcycle_view only (no LibTorch).
#include "lib/episode_view.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "golden_files.h"
#include "lib/trajectory_lines.h"
#include "lib/view_page.h"
#include "temp_dir.h"

namespace fullcycle::lib {
namespace {

using Catch::Matchers::Contains;

VehicleRecord Car(double x, int lane, bool obstacle = false) {
  VehicleRecord car;
  car.x = x;
  car.y = 4.0 * lane;
  car.lane = car.target_lane = lane;
  car.speed = obstacle ? 0.0 : 25.0;
  car.obstacle = obstacle;
  return car;
}

// A recorded step as an agent recording writes it (FGSM changed the action).
TrajectoryRecord AgentStep(int episode, int t) {
  TrajectoryRecord step;
  step.type = RecordType::kStep;
  step.episode = episode;
  step.t = t;
  step.action = 3;
  step.info_action = 3;
  step.obs = {{1.0, 0.5, 0.25}, {1.0, 0.1, -0.2}};
  step.reward = 0.75;
  step.clean_reward = 0.875;
  step.ego = Car(100.0 + 20.0 * t, 1);
  step.ego.is_ego = true;
  step.others = {Car(150.0, 0), Car(180.0 + t, 2, true)};
  step.agent = AgentDecision{{0.5, 0.25, -0.125, 1.5, 0.0}, 3, 1, {{0, 0.05, -0.05}, {0, 0, 0.05}}};
  return step;
}

TrajectoryRecord Reset(int episode) {
  TrajectoryRecord reset;
  reset.type = RecordType::kReset;
  reset.episode = episode;
  reset.seeded = episode == 0;
  reset.obs = {{1.0, 0.5, 0.25}, {1.0, 0.1, -0.2}};
  reset.ego = Car(100.0, 1);
  reset.ego.is_ego = true;
  reset.others = {Car(150.0, 0), Car(180.0, 2, true)};
  return reset;
}

TrajectoryRecord RoundTrip(const TrajectoryRecord& record) {
  return RecordFromJson(Json::parse(DumpJson(RecordToJson(record))), "test");
}

TEST_CASE("the recording fields round-trip through the reader", "[view][trajectory]") {
  const TrajectoryRecord step = AgentStep(4, 7);
  const TrajectoryRecord back = RoundTrip(step);
  REQUIRE(back.agent.has_value());
  CHECK(back.agent->q_values == step.agent->q_values);
  CHECK(back.agent->greedy_action == 3);
  CHECK(back.agent->clean_action == 1);
  CHECK(back.agent->perturbation == step.agent->perturbation);
  CHECK(back.clean_reward == step.clean_reward);
  CHECK_FALSE(back.others[0].obstacle);
  CHECK(back.others[1].obstacle);
  CHECK(DumpJson(RecordToJson(back)) == DumpJson(RecordToJson(step)));

  // Without them (highway-env's schema) nothing is added, and nothing is read.
  TrajectoryRecord plain = step;
  plain.agent.reset();
  plain.clean_reward.reset();
  plain.others[1].obstacle = false;
  const std::string text = DumpJson(RecordToJson(plain));
  for (const char* key : {"agent", "clean_reward", "obstacle"}) CHECK_THAT(text, !Contains(key));
  const TrajectoryRecord plain_back = RoundTrip(plain);
  CHECK_FALSE(plain_back.agent.has_value());
  CHECK_FALSE(plain_back.clean_reward.has_value());
  CHECK_FALSE(plain_back.others[1].obstacle);
}

TEST_CASE("mistyped recording fields are named in the error", "[view][trajectory]") {
  Json object = RecordToJson(AgentStep(0, 1));
  object["agent"]["q_values"] = "high";
  CHECK_THROWS_WITH(RecordFromJson(object, "f:3"), "f:3: agent.q_values: expected a list");
  object = RecordToJson(AgentStep(0, 1));
  object["others"][1]["obstacle"] = 1;
  CHECK_THROWS_WITH(RecordFromJson(object, "f:3"),
                    "f:3: others[1].obstacle: expected true or false, got 1");
  object = RecordToJson(AgentStep(0, 1));
  object["agent"].erase("clean_action");
  CHECK_THROWS_WITH(RecordFromJson(object, "f:3"), "f:3: agent.clean_action: missing");
}

TEST_CASE("numbers are rounded for the page", "[view]") {
  CHECK(RoundedNumber(1234.5678, 2).dump() == "1234.57");
  CHECK(RoundedNumber(-0.00004, 4).dump() == "0");
  CHECK(RoundedNumber(-0.0, 2).dump() == "0");
  CHECK(RoundedNumber(5.0, 3).dump() == "5");
  CHECK(RoundedNumber(0.049999998658895, 4).dump() == "0.05");  // a float32 0.05, widened
  CHECK(RoundedNumber(std::nan(""), 2).is_null());
}

TEST_CASE("a golden file's episodes are summarised as its records say", "[view]") {
  const std::string path = testing::GoldenFile("paper_multi_s0.jsonl");
  const TrajectoryLines lines = ReadTrajectoryLines(path);
  const ViewData data = ReadViewData({path});
  REQUIRE(data.episodes() == 3);
  std::size_t frames = 0;
  for (std::size_t e = 0; e < 3; ++e) {
    INFO("episode " << e);
    const Json& episode = data.json()["episodes"][e];
    double episode_return = 0.0;
    int steps = 0;
    bool crashed = false;
    for (const auto& record : lines.records) {
      if (record.episode != static_cast<int>(e)) continue;
      if (record.type == RecordType::kStep) {
        ++steps;
        episode_return += record.reward;
      }
      crashed = crashed || record.ego.crashed;
    }
    CHECK(episode["steps"] == steps);
    CHECK(episode["frames"].size() == static_cast<std::size_t>(steps + 1));
    CHECK(episode["return"].get<double>() == Approx(episode_return).margin(1e-4));
    CHECK(episode["crashed"] == crashed);
    CHECK(episode["lanes"] == 5);
    CHECK(episode["agent"] == false);
    CHECK(episode["action_names"][3] == "FASTER");
    CHECK(episode["features"] == Json::array({"presence", "x", "y", "vx", "vy"}));
    frames += episode["frames"].size();
  }
  CHECK(frames == lines.records.size());
  // Frame 5 of episode 0 is record 5: the ego and the first car at 1 cm.
  const Json& frame = data.json()["episodes"][0]["frames"][5];
  const TrajectoryRecord& record = lines.records[5];
  CHECK(frame["t"] == record.t);
  CHECK(frame["a"] == record.action);
  CHECK(frame["e"][0].get<double>() == Approx(record.ego.x).margin(0.005));
  CHECK(frame["e"][1].get<double>() == Approx(record.ego.y).margin(0.005));
  CHECK(frame["o"].size() == record.others.size());
  CHECK(frame["o"][0][0].get<double>() == Approx(record.others[0].x).margin(0.005));
  CHECK_FALSE(frame.contains("q"));
}

TEST_CASE("an agent recording's frames carry the decision", "[view]") {
  TrajectoryLines lines;
  lines.header = {{"type", "header"},
                  {"generator", "fullcycle-eval"},
                  {"recording",
                   {{"config", "dqn_fullcycle"},
                    {"attacks", {{{"type", "action"}}, {{"type", "observation"}}}}}}};
  lines.records = {Reset(2), AgentStep(2, 1), AgentStep(2, 2)};
  lines.records[2].agent->perturbation = {{0, 0, 0}, {0, 0, 0}};
  ViewData data;
  data.AddFile("rec.jsonl", lines);
  const Json& episode = data.json()["episodes"][0];
  CHECK(episode["episode"] == 2);
  CHECK(episode["generator"] == "fullcycle-eval");
  CHECK(episode["config"] == "dqn_fullcycle");
  CHECK(episode["attacks"] == "action, observation");
  CHECK(episode["agent"] == true);
  CHECK(episode["obstacles"] == 1);
  CHECK(episode["lanes"] == 4);  // highway-v0's default when the header has no config
  const Json& step = episode["frames"][1];
  CHECK(step["q"] == Json::array({0.5, 0.25, -0.125, 1.5, 0}));
  CHECK(step["g"] == 3);
  CHECK(step["c"] == 1);
  CHECK(step["cr"] == 0.875);
  CHECK(step["p"][0] == Json::array({0, 0.05, -0.05}));
  CHECK(step["o"][1][3] == kViewObstacle);
  CHECK_FALSE(episode["frames"][2].contains("p"));  // an all-zero perturbation is left out
}

TEST_CASE("a step before its episode's reset is refused", "[view]") {
  TrajectoryLines lines;
  lines.header = {{"type", "header"}};
  lines.records = {AgentStep(0, 1)};
  ViewData data;
  CHECK_THROWS_WITH(data.AddFile("x.jsonl", lines),
                    "x.jsonl: record 1 (step, episode 0, t 1) is not after its episode's reset");
  lines.records = {Reset(0), AgentStep(1, 1)};
  CHECK_THROWS_AS(data.AddFile("x.jsonl", lines), TrajectoryFileError);
}

TEST_CASE("the embedded data cannot end its script element", "[view]") {
  const std::string evil = "</script><script>alert(1)</script><!-- & </SCRIPT >";
  const Json data = {{"episodes", Json::array()}, {"file", evil}};
  const std::string text = ScriptSafeJson(data);
  CHECK(text.find('<') == std::string::npos);
  CHECK(text.find('>') == std::string::npos);
  CHECK(text.find('&') == std::string::npos);
  CHECK(Json::parse(text) == data);
  CHECK(Json::parse(ScriptSafeJson({{"name", "a\xff"}}))["name"] == "a\xef\xbf\xbd");  // U+FFFD

  const std::string page = ViewPage(data, evil);
  const auto count = [&page](const std::string& what) {
    std::size_t n = 0;
    for (auto at = page.find(what); at != std::string::npos; at = page.find(what, at + 1)) ++n;
    return n;
  };
  CHECK(count("</script>") == 2);  // the data's element and the script's, nothing else
  CHECK(count("<script") == 2);
  CHECK_THAT(page, Contains("<title>&lt;/script&gt;&lt;script&gt;alert(1)"));
  // Self-contained: nothing is fetched.
  for (const char* fetch : {"src=", "href=", "http://", "https://", "@import", "fetch("}) {
    INFO(fetch);
    CHECK(count(fetch) == 0);
  }
  const std::string open = "<script type=\"application/json\" id=\"view-data\">";
  const std::size_t begin = page.find(open) + open.size();
  CHECK(Json::parse(page.substr(begin, page.find("</script>", begin) - begin)) == data);
}

TEST_CASE("a page of 1,000 episodes lists them all and stays a few MB", "[view]") {
  constexpr int kEpisodes = 1000;
  constexpr int kSteps = 40;
  constexpr int kCars = 20;
  TrajectoryLines lines;
  lines.header = {{"type", "header"}};
  for (int e = 0; e < kEpisodes; ++e) {
    TrajectoryRecord reset = Reset(e);
    reset.others.clear();
    for (int c = 0; c < kCars; ++c)
      reset.others.push_back(Car(1000.0 / 3.0 + 17.1234567 * c, c % 4));
    lines.records.push_back(reset);
    for (int t = 1; t <= kSteps; ++t) {
      TrajectoryRecord step = AgentStep(e, t);
      step.others = reset.others;
      for (auto& car : step.others) car.x += 25.123456789 * t;
      lines.records.push_back(std::move(step));
    }
  }
  ViewData data;
  data.AddFile("many.jsonl", lines);
  REQUIRE(data.episodes() == kEpisodes);
  CHECK(data.json()["episodes"][999]["episode"] == 999);
  CHECK(data.json()["episodes"][999]["steps"] == kSteps);
  const std::size_t bytes = ScriptSafeJson(data.json()).size();
  const double per_car = static_cast<double>(bytes) / (kEpisodes * (kSteps + 1) * (kCars + 1));
  INFO(bytes << " bytes");
  CHECK(per_car < 30.0);  // rounded numbers: "[1234.57,8,0,0]," per vehicle and frame
}

TEST_CASE("a directory stands for its trajectory files in name order", "[view]") {
  testing::TempDir dir;
  std::filesystem::create_directories(dir.File("rec"));
  for (const char* name : {"episode_000002.jsonl", "episode_000000.jsonl", "notes.txt"}) {
    std::ofstream(dir.File("rec") + "/" + name) << "\n";
  }
  const std::vector<std::string> files =
      ExpandViewPaths({dir.File("rec"), dir.File("rec/notes.txt")});
  CHECK(files == std::vector<std::string>{dir.File("rec") + "/episode_000000.jsonl",
                                          dir.File("rec") + "/episode_000002.jsonl",
                                          dir.File("rec/notes.txt")});
  CHECK_THROWS_WITH(ExpandViewPaths({dir.File("none.jsonl")}),
                    dir.File("none.jsonl") + ": no such file");
  std::filesystem::create_directories(dir.File("empty"));
  CHECK_THROWS_WITH(ExpandViewPaths({dir.File("empty")}),
                    dir.File("empty") + ": a directory without *.jsonl files");
}

}  // namespace
}  // namespace fullcycle::lib
