// Agent recordings (fullcycle-train --record-every, fullcycle-eval --record): the files are the
// run's episodes, each step's decision is what the agent computes again from the recorded
// observations, and recording changes nothing a run computes.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "agents/checkpoint.h"
#include "env/highway_env.h"
#include "lib/csv.h"
#include "lib/episode_recorder.h"
#include "lib/evaluate.h"
#include "lib/runner.h"
#include "lib/trajectory_lines.h"
#include "test/agents/torch_catch.h"
#include "test/lib/temp_dir.h"

namespace fullcycle::lib {
namespace {

namespace fs = std::filesystem;

constexpr double kEps = 0.05;  // the FGSM radius of the attack configs below
const char* const kFullCycle =
    "attacks=[{type: action, lambda: 3, mu: 60, d_min: 20, d_max: 120}, "
    "{type: observation, method: fgsm, eps: 0.05}, {type: reward, eps: 0.2, scope: run}]";

ExperimentConfig Config(const std::vector<std::string>& overrides) {
  return LoadExperimentConfig(std::string(FULLCYCLE_CONFIGS_DIR) + "/smoke.yaml", overrides);
}

RunOptions Options(const std::string& dir, std::int64_t record_every) {
  RunOptions options;
  options.out_dir = dir;
  options.quiet = true;
  options.record_every = record_every;
  return options;
}

// episodes.csv's rows as cells, the wall-clock column dropped.
std::vector<std::vector<std::string>> EpisodeRows(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::vector<std::string> cells; ReadCsvRecord(in, cells);) {
    cells.pop_back();
    rows.push_back(cells);
  }
  return rows;
}

std::vector<fs::path> Recordings(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".jsonl") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Checks that a recorded file holds one whole episode: its reset, then steps 1..n.
void CheckEpisodeShape(const TrajectoryLines& lines, std::int64_t index) {
  REQUIRE(lines.records.size() >= 2);
  CHECK(lines.records.front().type == RecordType::kReset);
  CHECK(lines.header["recording"]["episode"] == index);
  for (std::size_t i = 0; i < lines.records.size(); ++i) {
    CHECK(lines.records[i].episode == index);
    CHECK(lines.records[i].t == static_cast<int>(i));
  }
  const TrajectoryRecord& last = lines.records.back();
  CHECK((last.terminated || last.truncated));
}

TEST_CASE("training records every N-th episode and computes the same run", "[recording]") {
  testing::TempDir dir;
  const ExperimentConfig config = Config({"agent.updates=300", kFullCycle});
  RunTraining(config, Options(dir.File("plain"), 0));
  RunTraining(config, Options(dir.File("recorded"), 3));
  const auto rows = EpisodeRows(dir.File("plain") + "/episodes.csv");
  REQUIRE(rows == EpisodeRows(dir.File("recorded") + "/episodes.csv"));
  CHECK_FALSE(fs::exists(dir.File("plain") + "/recordings"));

  const std::vector<fs::path> files = Recordings(dir.File("recorded") + "/recordings");
  const std::size_t episodes = rows.size() - 1;  // the header row
  REQUIRE(files.size() == (episodes + 2) / 3);
  bool obstacle_seen = false;
  bool perturbed = false;
  for (std::size_t k = 0; k < files.size(); ++k) {
    const std::int64_t index = 3 * static_cast<std::int64_t>(k);
    INFO(files[k]);
    CHECK(files[k] == RecordingPath(dir.File("recorded") + "/recordings", index));
    const TrajectoryLines lines = ReadTrajectoryLines(files[k].string());
    CHECK(lines.header["generator"] == "fullcycle-train");
    CHECK(lines.header["recording"]["config"] == "smoke");
    CheckEpisodeShape(lines, index);
    // The episode is the run's: its steps and return are episodes.csv's row.
    const auto& row = rows[static_cast<std::size_t>(index) + 1];
    CHECK(row[0] == std::to_string(index));
    CHECK(std::to_string(lines.records.size() - 1) == row[2]);
    double episode_return = 0.0;
    for (std::size_t i = 1; i < lines.records.size(); ++i) {
      const TrajectoryRecord& step = lines.records[i];
      REQUIRE(step.agent.has_value());
      REQUIRE(step.clean_reward.has_value());
      episode_return += step.reward;
      CHECK(step.agent->q_values.size() == 5);
      for (const auto& values : step.agent->perturbation) {
        for (const double d : values) {
          CHECK(std::abs(d) <= kEps + 1e-6);
          perturbed = perturbed || d != 0.0;
        }
      }
      for (const auto& car : step.others) obstacle_seen = obstacle_seen || car.obstacle;
    }
    CHECK(std::stod(row[3]) == Approx(episode_return).margin(1e-6));
  }
  CHECK(obstacle_seen);
  CHECK(perturbed);
}

TEST_CASE("an evaluation's recording is what the agent decides on the recorded observations",
          "[recording]") {
  testing::TempDir dir;
  RunTraining(Config({"agent.updates=300"}), Options(dir.File("run"), 0));
  const std::string checkpoint = dir.File("run") + "/model.pt";
  EvaluationOptions options;
  options.episodes = 3;
  options.seed = 7;
  const ExperimentConfig clean = Config({});
  // A strong FGSM (eps 0.3), so that it changes some of the barely trained agent's actions.
  const ExperimentConfig attacked =
      Config({"attacks=[{type: action}, {type: observation, method: fgsm, eps: 0.3}]"});
  const RunMetrics unrecorded = EvaluateCheckpoint(attacked, checkpoint, options);
  options.record_dir = dir.File("attacked");
  // An earlier recording's episodes there are removed, other files kept.
  fs::create_directories(options.record_dir);
  std::ofstream(options.record_dir + "/episode_000042.jsonl") << "old\n";
  std::ofstream(options.record_dir + "/notes.txt") << "mine\n";
  const RunMetrics recorded = EvaluateCheckpoint(attacked, checkpoint, options);
  CHECK(recorded.mean_return == unrecorded.mean_return);
  CHECK(recorded.alp == unrecorded.alp);
  CHECK_FALSE(fs::exists(options.record_dir + "/episode_000042.jsonl"));
  CHECK(fs::exists(options.record_dir + "/notes.txt"));
  options.record_dir = dir.File("clean");
  EvaluateCheckpoint(clean, checkpoint, options);

  const env::EnvSpec spec = env::HighwayEnv(clean.env.config).Spec();
  agents::Learner learner(clean.agent, spec.ObsSize(), spec.num_actions, 0);
  agents::LoadCheckpoint(learner, checkpoint);
  int changed = 0;  // steps where the attack changed the action
  for (const char* name : {"clean", "attacked"}) {
    const std::vector<fs::path> files = Recordings(dir.File(name));
    REQUIRE(files.size() == 3);
    for (std::size_t k = 0; k < files.size(); ++k) {
      INFO(files[k]);
      const TrajectoryLines lines = ReadTrajectoryLines(files[k].string());
      CHECK(lines.header["generator"] == "fullcycle-eval");
      CHECK(lines.header["recording"]["checkpoint"] == checkpoint);
      CheckEpisodeShape(lines, static_cast<std::int64_t>(k));
      CHECK(lines.records.front().seeded == (k == 0));
      for (std::size_t i = 1; i < lines.records.size(); ++i) {
        const TrajectoryRecord& step = lines.records[i];
        REQUIRE(step.agent.has_value());
        // The clean observation is the record before; acted on is it plus the perturbation.
        std::vector<float> observed, acted;
        for (std::size_t r = 0; r < step.agent->perturbation.size(); ++r) {
          for (std::size_t c = 0; c < step.agent->perturbation[r].size(); ++c) {
            const double x = lines.records[i - 1].obs[r][c];
            observed.push_back(static_cast<float>(x));
            acted.push_back(static_cast<float>(x + step.agent->perturbation[r][c]));
          }
        }
        CHECK(step.action == step.agent->greedy_action);  // greedy evaluation
        CHECK(learner.GreedyAction(acted.data()) == step.agent->greedy_action);
        CHECK(learner.GreedyAction(observed.data()) == step.agent->clean_action);
        changed += step.agent->clean_action != step.action ? 1 : 0;
        const auto best =
            std::max_element(step.agent->q_values.begin(), step.agent->q_values.end());
        CHECK(*best - step.agent->q_values[static_cast<std::size_t>(step.action)] < 1e-5);
        if (std::string(name) == "clean") {
          CHECK(step.agent->clean_action == step.action);
          CHECK(acted == observed);
          CHECK(*step.clean_reward == step.reward);
          CHECK(std::none_of(step.others.begin(), step.others.end(),
                             [](const VehicleRecord& car) { return car.obstacle; }));
        }
      }
    }
  }
  CHECK(changed > 0);
}

TEST_CASE("a recording directory that cannot be created is reported", "[recording]") {
  testing::TempDir dir;
  std::ofstream(dir.File("file")) << "x";
  const ExperimentConfig config = Config({});
  CHECK_THROWS_AS(EpisodeRecorder(dir.File("file") + "/sub", config, {"fullcycle-eval", ""}),
                  TrajectoryFileError);
}

}  // namespace
}  // namespace fullcycle::lib
