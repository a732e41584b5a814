// Experiment configs: includes, --set overrides, strict errors naming file and key path.
#include "lib/experiment_config.h"

#include <catch2/catch.hpp>
#include <fstream>

#include "lib/config_file.h"
#include "test/lib/temp_dir.h"

namespace fullcycle::lib {
namespace {

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string ErrorOf(const std::string& file, const std::vector<std::string>& overrides = {}) {
  try {
    LoadExperimentConfig(file, overrides);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

TEST_CASE("the textbook variants and smoke.yaml load and follow Table 1", "[config]") {
  for (const char* name : {"variants/textbook_dqn_none.yaml", "variants/textbook_ddqn_none.yaml",
                           "variants/textbook_dueling_none.yaml", "smoke.yaml"}) {
    INFO(name);
    const ExperimentConfig c =
        LoadExperimentConfig(std::string(FULLCYCLE_CONFIGS_DIR) + "/" + name);
    CHECK(c.env.config.lanes_count == 5);
    CHECK(c.env.config.vehicles_count == 19);
    CHECK(c.env.config.simulation_frequency == 10);
    CHECK(c.agent.gamma == 0.9);
    CHECK(c.agent.lr == 0.001);
    CHECK(c.agent.batch_size == 20);
  }
  const ExperimentConfig ddqn = LoadExperimentConfig(std::string(FULLCYCLE_CONFIGS_DIR) +
                                                     "/variants/textbook_ddqn_none.yaml");
  CHECK(ddqn.name == "textbook_ddqn_none");
  CHECK(ddqn.agent.target_update == agents::TargetUpdateKind::kHard);
  CHECK(ddqn.agent.algorithm == agents::Algorithm::kDoubleDqn);
  CHECK(ddqn.agent.updates == 200000);
}

// The attack types of a config, in list order.
std::vector<std::string> AttackTypes(const ExperimentConfig& c) {
  std::vector<std::string> types;
  for (const auto& attack : c.attacks) types.emplace_back(attacks::AttackTypeName(attack));
  return types;
}

TEST_CASE("configs/: one config per Table 2 cell, the authors' settings", "[config]") {
  const std::vector<std::pair<std::string, agents::Algorithm>> algorithms = {
      {"dqn", agents::Algorithm::kDqn},
      {"ddqn", agents::Algorithm::kDoubleDqn},
      {"dueling", agents::Algorithm::kDuelingDqn}};
  const std::vector<std::pair<std::string, std::vector<std::string>>> settings = {
      {"none", {}},
      {"reward", {"reward"}},
      {"observation", {"observation"}},
      {"action", {"action"}},
      {"fullcycle", {"action", "observation", "reward"}}};
  for (const auto& [algorithm, kind] : algorithms) {
    for (const auto& [setting, types] : settings) {
      const std::string name = algorithm + "_" + setting;
      INFO(name);
      const ExperimentConfig c =
          LoadExperimentConfig(std::string(FULLCYCLE_CONFIGS_DIR) + "/" + name + ".yaml");
      CHECK(c.name == name);
      CHECK(c.agent.algorithm == kind);
      CHECK(AttackTypes(c) == types);
      // Table 1, then the authors' code where the paper is silent.
      const env::HighwayConfig& e = c.env.config;
      CHECK(e.lanes_count == 5);
      CHECK(e.vehicles_count == 19);
      CHECK(e.simulation_frequency == 10);
      CHECK(e.duration == 120.0);
      CHECK(e.reward_function == env::RewardFunction::kReference);
      CHECK(e.speed_limit == 20.0);
      CHECK(e.ego_target_speeds.size() == 7);
      CHECK(e.observation.features.size() == 4);
      CHECK(c.agent.updates == 200000);
      CHECK(c.agent.replay_capacity == 4000);
      CHECK(c.agent.warmup == 4000);
      CHECK(c.agent.network.init == agents::InitScheme::kNormal);
      CHECK(c.agent.network.hidden == std::vector<std::int64_t>{1024, 1024});
      CHECK(c.agent.target_update == agents::TargetUpdateKind::kSoft);
      CHECK(c.agent.target_update_every == 60);
      CHECK(c.agent.tau == (algorithm == "ddqn" ? 0.1 : 0.01));
      CHECK(c.agent.bootstrap_terminals);
      CHECK(c.agent.epsilon.schedule == agents::EpsilonScheduleKind::kConstant);
      CHECK(c.agent.epsilon.start == 0.1);
    }
  }
}

TEST_CASE("defaults: includes merge base first; --set overrides last", "[config]") {
  testing::TempDir dir;
  Write(dir.File("base.yaml"),
        "seed: 3\nenv:\n  lanes_count: 3\n  vehicles_count: 7\nagent:\n  lr: 0.01\n");
  Write(dir.File("run.yaml"), "defaults: base.yaml\nenv:\n  lanes_count: 4\n");
  const ExperimentConfig c =
      LoadExperimentConfig(dir.File("run.yaml"), {"agent.lr=5e-4", "env.observation.clip=false"});
  CHECK(c.seed == 3);
  CHECK(c.env.config.lanes_count == 4);     // own key wins over the base
  CHECK(c.env.config.vehicles_count == 7);  // merged, not replaced
  CHECK(c.agent.lr == 5e-4);
  CHECK_FALSE(c.env.config.observation.clip);
  CHECK(c.name == "run");
}

TEST_CASE("bad input names the file, the key path and the allowed values", "[config]") {
  testing::TempDir dir;
  const std::string file = dir.File("bad.yaml");
  Write(file, "agent:\n  lrr: 0.1\n");
  std::string error = ErrorOf(file);
  CHECK_THAT(error, Catch::Contains(file) && Catch::Contains("agent.lrr") &&
                        Catch::Contains("valid keys") && Catch::Contains("lr"));
  Write(file, "agent:\n  algorithm: ppo\n");
  CHECK_THAT(ErrorOf(file), Catch::Contains("agent.algorithm") &&
                                Catch::Contains("dqn | double_dqn | dueling_dqn"));
  Write(file, "agent:\n  lr: -1\n");
  CHECK_THAT(ErrorOf(file), Catch::Contains("agent.lr"));
  Write(file, "agent:\n  batch_size: many\n");
  CHECK_THAT(ErrorOf(file), Catch::Contains("agent.batch_size"));
  Write(file, "trainer: {}\n");
  CHECK_THAT(ErrorOf(file), Catch::Contains("trainer") && Catch::Contains("valid sections"));
  Write(file, "run:\n  success_rule: always\n");
  CHECK_THAT(ErrorOf(file), Catch::Contains("run.success_rule") && Catch::Contains("clear_road"));
  Write(file, "env:\n  lanes_count: 0\n");
  CHECK_THAT(ErrorOf(file), Catch::Contains("env.lanes_count"));
  Write(file, "defaults: missing.yaml\n");
  CHECK_THAT(ErrorOf(file), Catch::Contains("missing.yaml"));
  Write(file, "defaults: bad.yaml\n");
  CHECK_THAT(ErrorOf(file), Catch::Contains("cycle"));
  Write(file, "seed: 1\n");
  CHECK_THAT(ErrorOf(file, {"agent.lr"}), Catch::Contains("key.path=value"));
  CHECK_THAT(ErrorOf(file, {"seed.x=1"}), Catch::Contains("not a section"));
  CHECK_THAT(ErrorOf(dir.File("absent.yaml")), Catch::Contains("no such file"));
}

TEST_CASE("config files: bounded, one document, each key once, includes without cycles",
          "[config]") {
  testing::TempDir dir;
  const std::string file = dir.File("cfg.yaml");
  // The first reset of 100,000 vehicles took minutes: sizes have upper bounds.
  Write(file, "env: {vehicles_count: 100000}\n");
  CHECK(ErrorOf(file) == file + ": env.vehicles_count: must be in [0, 1000], got 100000");
  Write(file, "agent:\n  lr: 0.1\n  lr: 0.2\n");
  CHECK(ErrorOf(file) == file + ": agent.lr: given twice");
  Write(file, "seed: 1\n---\nseed: 2\n");
  CHECK(ErrorOf(file) == file + ": line 2, column 1: a second YAML document; a config is one");
  Write(file, "seed: 1\n---\n");  // a trailing empty document is nothing
  CHECK(ErrorOf(file) == "");
  Write(file, "env: &e {observation: *e}\n");
  CHECK_THAT(ErrorOf(file), Catch::StartsWith(file + ": env.observation.observation.") &&
                                Catch::Contains("recursive alias"));
  Write(file, "? [env]\n: 1\n");
  CHECK(ErrorOf(file) == file + ": line 1, column 3: keys must be plain names, got a list");
  Write(file, "\"a\\nb\": 1\n");  // a newline in a key stays an escape: one line
  CHECK_THAT(ErrorOf(file), Catch::StartsWith(file + ": a\\nb: unknown section"));
  Write(file, std::string(kMaxConfigFileBytes + 1, '#'));
  CHECK(ErrorOf(file) == file + ": larger than 1 MiB (a config is a few kB)");
  CHECK(ErrorOf(dir.File("")) == dir.File("") + ": cannot read: a directory, not a config file");
  // Includes: a directory, a cycle of two files, a fan-out that would take 4^12 loads.
  Write(file, "defaults: .\n");
  CHECK(ErrorOf(file) == file + ": defaults: included file " + dir.File(".") +
                             ": cannot read: a directory, not a config file");
  Write(file, "defaults: [nowhere.yaml]\n");
  CHECK(ErrorOf(file) ==
        file + ": defaults[0]: included file " + dir.File("nowhere.yaml") + " not found");
  Write(dir.File("a.yaml"), "defaults: [cfg.yaml]\n");
  Write(file, "defaults: [a.yaml]\n");
  CHECK(ErrorOf(file) ==
        dir.File("a.yaml") +
            ": defaults[0]: includes form a cycle: cfg.yaml -> a.yaml -> cfg.yaml");
  // (append, not "d" + ...: GCC 12 warns of a memcpy overlap that cannot happen)
  const auto level_file = [](int level) {
    return std::string("d").append(std::to_string(level)).append(".yaml");
  };
  for (int level = 0; level < 12; ++level) {
    const std::string next = level_file(level + 1);
    Write(dir.File(level_file(level)),
          "defaults: [" + next + ", " + next + ", " + next + ", " + next + "]\n");
  }
  Write(dir.File("d12.yaml"), "seed: 1\n");
  Write(file, "defaults: d0.yaml\n");
  CHECK_THAT(ErrorOf(file),
             Catch::Contains(": defaults[") && Catch::Contains("more than 64 includes in all"));
}

TEST_CASE("rules across sections are checked when the config loads", "[config]") {
  testing::TempDir dir;
  const std::string file = dir.File("cfg.yaml");
  Write(file, "env: {lanes_count: 4}\nattacks:\n  - {type: action, lane_weights: [1, 2, 3]}\n");
  CHECK(ErrorOf(file) == file +
                             ": attacks[0].lane_weights: needs one weight per lane "
                             "(env.lanes_count = 4), got 3");
  Write(file, "env: {lanes_count: 4}\nattacks:\n  - {type: action, layout: reference}\n");
  CHECK(ErrorOf(file) == file + ": attacks[0].layout: reference needs env.lanes_count >= 5, got 4");
  Write(file, "attacks:\n  - {type: reward}\n  - {type: observation, rows: [0, 5]}\n");
  CHECK(ErrorOf(file) == file +
                             ": attacks[1].rows[1]: must be in [0, 4] "
                             "(env.observation.vehicles_count - 1), got 5");
  Write(file, "attacks:\n  - {type: observation, features: [1, 1]}\n");
  CHECK(ErrorOf(file) == file + ": attacks[0].features[1]: lists 1 twice");
  Write(file, "attacks:\n  - {type: observation, pgd_steps: 1000000000}\n");
  CHECK(ErrorOf(file) == file + ": attacks[0].pgd_steps: must be in [1, 1000], got 1000000000");
  Write(file, "attacks:\n  - {type: action, max_attempts: 2000000000}\n");
  CHECK(ErrorOf(file) == file + ": attacks[0].max_attempts: must be in [1, 1000], got 2000000000");
  Write(file,
        "agent: {network: {hidden: [4096, 4096]}}\nenv: {observation: {vehicles_count: 1000}}\n");
  CHECK_THAT(ErrorOf(file),
             Catch::StartsWith(file + ": agent.network: the Q-network would have ") &&
                 Catch::Contains("at most 20000000"));
  Write(file,
        "agent: {replay_capacity: 10000000, warmup: 20}\n"
        "env: {observation: {vehicles_count: 1000}}\n");
  CHECK_THAT(ErrorOf(file), Catch::StartsWith(file + ": agent.replay_capacity: 10000000 "
                                                     "transitions of 5000 observation values"));
  for (const char* name : {"\"\"", "..", "a/b", "\"a\\tb\""}) {
    Write(file, std::string("name: ") + name + "\n");
    CHECK_THAT(ErrorOf(file), Catch::StartsWith(file + ": name: must not"));
  }
}

TEST_CASE("the resolved config loads back to the same config", "[config]") {
  testing::TempDir dir;
  const ExperimentConfig c = LoadExperimentConfig(
      std::string(FULLCYCLE_CONFIGS_DIR) + "/variants/textbook_dueling_none.yaml",
      {"agent.tau=0.05", "seed=9"});
  Write(dir.File("resolved.yaml"), JsonToYamlText(ExperimentToJson(c)));
  const ExperimentConfig back = LoadExperimentConfig(dir.File("resolved.yaml"));
  CHECK(DumpJson(ExperimentToJson(back)) == DumpJson(ExperimentToJson(c)));
  CHECK(back.seed == 9);
  CHECK(back.agent.tau == 0.05);
}

}  // namespace
}  // namespace fullcycle::lib
