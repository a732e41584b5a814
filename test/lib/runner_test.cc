// The training runner end to end: outputs, determinism, overwrite protection, learning.
#include "lib/runner.h"

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "agents/checkpoint.h"
#include "env/highway_env.h"
#include "lib/evaluate.h"
#include "lib/version.h"
#include "test/agents/torch_catch.h"
#include "test/lib/temp_dir.h"

namespace fullcycle::lib {
namespace {

std::string SmokeConfig() { return std::string(FULLCYCLE_CONFIGS_DIR) + "/smoke.yaml"; }

// The file's lines with the last `drop` columns removed (the wall-clock columns).
std::vector<std::string> WithoutLastColumns(const std::filesystem::path& path, int drop) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    for (int i = 0; i < drop; ++i) line = line.substr(0, line.rfind(','));
    lines.push_back(line);
  }
  return lines;
}

RunOptions Options(const std::string& dir) {
  RunOptions options;
  options.out_dir = dir;
  options.quiet = true;
  return options;
}

TEST_CASE("a run writes its outputs, and is byte-identical for the same seed",
          "[runner][determinism]") {
  testing::TempDir dir;
  const ExperimentConfig config = LoadExperimentConfig(SmokeConfig(), {"agent.updates=400"});
  const RunOutcome a = RunTraining(config, Options(dir.File("a")));
  RunTraining(config, Options(dir.File("b")));
  for (const char* file : {"config.yaml", "episodes.csv", "summary.csv", "train.log", "model.pt"}) {
    INFO(file);
    CHECK(std::filesystem::exists(dir.File("a") + "/" + file));
  }
  CHECK(a.updates == 400);
  CHECK(a.metrics.episodes > 0);
  const auto episodes_a = WithoutLastColumns(dir.File("a") + "/episodes.csv", 1);
  CHECK(episodes_a.size() > 10);
  CHECK(episodes_a == WithoutLastColumns(dir.File("b") + "/episodes.csv", 1));
  CHECK(WithoutLastColumns(dir.File("a") + "/summary.csv", 2) ==
        WithoutLastColumns(dir.File("b") + "/summary.csv", 2));

  ExperimentConfig other = config;
  other.seed = 1;
  RunTraining(other, Options(dir.File("c")));
  CHECK(episodes_a != WithoutLastColumns(dir.File("c") + "/episodes.csv", 1));
}

TEST_CASE("config.yaml records the version and the commit of the build", "[runner]") {
  testing::TempDir dir;
  const ExperimentConfig config = LoadExperimentConfig(SmokeConfig(), {"agent.updates=20"});
  RunTraining(config, Options(dir.File("run")));
  std::ifstream in(dir.File("run") + "/config.yaml");
  std::string first_line;
  std::getline(in, first_line);
  const std::string commit = GitCommit();
  CHECK(std::regex_match(commit, std::regex("unknown|[0-9a-f]{7,40}(-dirty)?")));
  CHECK_THAT(first_line, Catch::Contains(std::string(kVersion) + " (commit " + commit + ")"));
}

TEST_CASE("a finished run is not overwritten without --force", "[runner]") {
  testing::TempDir dir;
  const ExperimentConfig config = LoadExperimentConfig(SmokeConfig(), {"agent.updates=50"});
  RunTraining(config, Options(dir.File("run")));
  CHECK_THROWS_AS(RunTraining(config, Options(dir.File("run"))), RunDirError);
  RunOptions force = Options(dir.File("run"));
  force.force = true;
  CHECK(RunTraining(config, force).updates == 50);
}

TEST_CASE("warm-up episodes are marked and excluded", "[runner]") {
  testing::TempDir dir;
  const ExperimentConfig config = LoadExperimentConfig(SmokeConfig(), {"agent.updates=100"});
  const RunOutcome outcome = RunTraining(config, Options(dir.File("run")));
  std::ifstream in(dir.File("run") + "/episodes.csv");
  std::string line;
  std::getline(in, line);
  int warmup = 0;
  int train = 0;
  std::int64_t train_steps = 0;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::string index, phase, steps;
    std::getline(cells, index, ',');
    std::getline(cells, phase, ',');
    std::getline(cells, steps, ',');
    if (phase == "warmup") ++warmup;
    if (phase == "train") {
      ++train;
      train_steps += std::stoll(steps);
    }
  }
  CHECK(warmup > 0);
  CHECK(train == outcome.metrics.episodes);
  CHECK(train_steps == outcome.metrics.actions);
  CHECK(outcome.env_steps >= config.agent.warmup + outcome.updates - 1);
}

TEST_CASE("learning smoke test: a short training beats the untrained policy",
          "[runner][learning]") {
  // An easy road: few cars, short episodes; reward is mostly "do not crash, drive fast".
  const std::vector<std::string> easy = {"agent.updates=6000",
                                         "agent.warmup=500",
                                         "agent.target_update=hard",
                                         "agent.target_update_every=100",
                                         "agent.bootstrap_terminals=false",
                                         "agent.epsilon.schedule=linear",
                                         "agent.epsilon.start=1.0",
                                         "agent.epsilon.end=0.05",
                                         "agent.epsilon.decay_steps=3000",
                                         "env.vehicles_count=10",
                                         "env.duration=15"};
  const ExperimentConfig config = LoadExperimentConfig(SmokeConfig(), easy);
  env::HighwayEnv eval_env(config.env.config);
  EvaluationOptions eval;
  eval.episodes = 30;
  eval.seed = 12345;

  agents::Learner untrained(config.agent, eval_env.Spec().ObsSize(), 5, config.seed);
  const RunMetrics before = EvaluatePolicy(untrained, eval_env, eval);

  testing::TempDir dir;
  RunTraining(config, Options(dir.File("run")));
  agents::Learner trained(config.agent, eval_env.Spec().ObsSize(), 5, config.seed);
  agents::LoadCheckpoint(trained, dir.File("run") + "/model.pt");
  const RunMetrics after = EvaluatePolicy(trained, eval_env, eval);
  INFO("greedy mean return: untrained " << before.mean_return << ", trained " << after.mean_return);
  CHECK(after.mean_return > before.mean_return + 1.0);
}

}  // namespace
}  // namespace fullcycle::lib
