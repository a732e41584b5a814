// The `attacks:` section (parse, errors, round trip) and the runner with attacks (an attack that
// changes nothing leaves the run byte-identical).
#include <fstream>
#include <sstream>

#include "lib/attack_config_yaml.h"
#include "lib/experiment_config.h"
#include "lib/runner.h"
#include "test/agents/torch_catch.h"  // after the torch headers: Catch2's CHECK, not glog's
#include "test/lib/temp_dir.h"

namespace fullcycle::lib {
namespace {

std::string WriteConfig(const testing::TempDir& dir, const std::string& body) {
  const std::string path = dir.File("config.yaml");
  std::ofstream(path) << "defaults: " << FULLCYCLE_CONFIGS_DIR << "/smoke.yaml\n" << body;
  return path;
}

std::string ErrorOf(const std::string& path) {
  try {
    LoadExperimentConfig(path);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "no error";
}

TEST_CASE("attacks: are read into typed configs and written back loadably", "[attacks][config]") {
  testing::TempDir dir;
  const std::string path = WriteConfig(dir, R"(attacks:
  - {type: reward, eps: 0.3, scope: run}
  - {type: observation, method: pgd, loss: neg_max_q, rows: [1, 2], pgd_steps: 3}
  - {type: action, lambda: 1.5, lane_weights: [1, 1, 1, 1, 2]}
)");
  const ExperimentConfig config = LoadExperimentConfig(path);
  REQUIRE(config.attacks.size() == 3);
  const auto& reward = std::get<attacks::RewardCappingConfig>(config.attacks[0].options);
  CHECK(reward.eps == 0.3);
  CHECK(reward.scope == attacks::CapScope::kRun);
  const auto& obs = std::get<attacks::ObservationAttackConfig>(config.attacks[1].options);
  CHECK(obs.method == attacks::ObservationMethod::kPgd);
  CHECK(obs.loss == attacks::ObservationLoss::kNegMaxQ);
  CHECK((obs.rows == std::vector<int>{1, 2}));
  CHECK(obs.pgd_steps == 3);
  CHECK(obs.eps == 0.05);  // default
  const auto& action = std::get<attacks::LaneObstaclesConfig>(config.attacks[2].options);
  CHECK(action.lambda == 1.5);
  CHECK(action.lane_weights.size() == 5);

  const Json json = ExperimentToJson(config);
  CHECK(json["attacks"][0]["type"] == "reward");
  CHECK(json["attacks"][1]["method"] == "pgd");
  const std::string resolved = dir.File("resolved.yaml");
  std::ofstream(resolved) << JsonToYamlText(json);
  CHECK(ExperimentToJson(LoadExperimentConfig(resolved)) == json);

  // Without attacks the resolved config has no attacks key (as before this section existed).
  CHECK_FALSE(ExperimentToJson(LoadExperimentConfig(WriteConfig(dir, ""))).contains("attacks"));
}

TEST_CASE("bad attack entries name the file, the key path and the valid values",
          "[attacks][config]") {
  testing::TempDir dir;
  auto error_of = [&](const std::string& body) { return ErrorOf(WriteConfig(dir, body)); };
  const std::string unknown_type = error_of("attacks: [{type: wind}]\n");
  CHECK_THAT(unknown_type, Catch::Contains("attacks[0].type") &&
                               Catch::Contains("reward | observation | action") &&
                               Catch::Contains("config.yaml"));
  CHECK_THAT(error_of("attacks: [{type: reward}, {type: observation, eps: -1}]\n"),
             Catch::Contains("attacks[1].eps"));
  CHECK_THAT(error_of("attacks: [{type: reward, epsilon: 0.1}]\n"),
             Catch::Contains("attacks[0].epsilon") && Catch::Contains("valid keys: type, eps"));
  CHECK_THAT(error_of("attacks: [{type: reward, scope: forever}]\n"),
             Catch::Contains("attacks[0].scope") && Catch::Contains("episode | run"));
  CHECK_THAT(error_of("attacks: [{type: action, d_min: 50, d_max: 10}]\n"),
             Catch::Contains("attacks[0].d_max"));
  CHECK_THAT(error_of("attacks: [{eps: 1}]\n"),
             Catch::Contains("attacks[0]") && Catch::Contains("missing `type:`"));
  CHECK_THAT(error_of("attacks: {type: reward}\n"), Catch::Contains("expected a list"));
}

RunOptions Quiet(const std::string& dir) {
  RunOptions options;
  options.out_dir = dir;
  options.quiet = true;
  return options;
}

std::string EpisodesWithoutWallClock(const std::string& dir) {
  std::ifstream in(dir + "/episodes.csv");
  std::string all;
  for (std::string line; std::getline(in, line);) all += line.substr(0, line.rfind(',')) + "\n";
  return all;
}

TEST_CASE("attacks that change nothing leave the run byte-identical", "[attacks][determinism]") {
  testing::TempDir dir;
  const std::string smoke = std::string(FULLCYCLE_CONFIGS_DIR) + "/smoke.yaml";
  const ExperimentConfig plain = LoadExperimentConfig(smoke, {"agent.updates=300"});
  const ExperimentConfig null_attack =
      LoadExperimentConfig(smoke, {"agent.updates=300", "attacks=[{type: observation, eps: 0}]"});
  RunTraining(plain, Quiet(dir.File("plain")));
  RunTraining(null_attack, Quiet(dir.File("null")));
  const std::string episodes = EpisodesWithoutWallClock(dir.File("plain"));
  CHECK(episodes.size() > 100);
  CHECK(episodes == EpisodesWithoutWallClock(dir.File("null")));
}

TEST_CASE("store_perturbed: replay gets what the agent saw", "[attacks][runner]") {
  testing::TempDir dir;
  const std::string smoke = std::string(FULLCYCLE_CONFIGS_DIR) + "/smoke.yaml";
  const std::string updates = "agent.updates=300";
  auto run = [&](const std::string& name, const std::string& attack) {
    RunTraining(LoadExperimentConfig(smoke, {updates, "attacks=[" + attack + "]"}),
                Quiet(dir.File(name)));
    return EpisodesWithoutWallClock(dir.File(name));
  };
  // A zero perturbation stored or not: the same run (the bookkeeping itself changes nothing).
  const std::string zero_clean = run("zero_clean", "{type: observation, eps: 0}");
  CHECK(zero_clean == run("zero_stored", "{type: observation, eps: 0, store_perturbed: true}"));
  // A real perturbation: storing it changes what is learned, hence the run.
  const std::string clean = run("clean", "{type: observation, eps: 0.2}");
  CHECK(clean != run("stored", "{type: observation, eps: 0.2, store_perturbed: true}"));
}

TEST_CASE("under reward capping episodes.csv keeps the clean return", "[attacks][runner]") {
  testing::TempDir dir;
  const ExperimentConfig config =
      LoadExperimentConfig(std::string(FULLCYCLE_CONFIGS_DIR) + "/smoke.yaml",
                           {"agent.updates=300", "attacks=[{type: reward, eps: 0.2}]"});
  RunTraining(config, Quiet(dir.File("run")));
  std::ifstream in(dir.File("run") + "/episodes.csv");
  std::string line;
  std::getline(in, line);
  REQUIRE(line.rfind("episode,phase,steps,return,clean_return", 0) == 0);
  int rows = 0;
  int capped = 0;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::string cell[5];
    for (auto& c : cell) std::getline(cells, c, ',');
    const double attacked = std::stod(cell[3]);
    const double clean = std::stod(cell[4]);
    CHECK(attacked <= clean + 1e-12);  // capping only ever scales down here
    capped += attacked < clean ? 1 : 0;
    ++rows;
  }
  CHECK(rows > 10);
  CHECK(capped * 10 >= rows * 9);  // the first positive reward of an episode is always capped
}

}  // namespace
}  // namespace fullcycle::lib
