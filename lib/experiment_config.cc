// Experiment configs: includes, overrides, strict typed reading of every section.
#include "lib/experiment_config.h"

#include <algorithm>
#include <sstream>

#include "lib/agent_config_yaml.h"
#include "lib/attack_config_yaml.h"
#include "lib/config_checks.h"
#include "lib/config_file.h"
#include "lib/yaml_enum.h"

namespace fullcycle::lib {
namespace {

namespace fs = std::filesystem;

// Applies "a.b.c=value" to the tree.
void ApplyOverride(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + assignment + ": expected key.path=value");
  }
  const std::string key_path = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& error) {
    throw ConfigError("--set " + assignment + ": the value is not valid YAML: " + error.what());
  }
  std::vector<std::string> keys;
  std::stringstream parts(key_path);
  for (std::string part; std::getline(parts, part, '.');) {
    if (part.empty()) throw ConfigError("--set " + assignment + ": empty key in the path");
    keys.push_back(part);
  }
  std::vector<YAML::Node> chain = {root};
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node child = chain.back()[keys[i]];
    if (!child || child.IsNull()) {
      chain.back()[keys[i]] = YAML::Node(YAML::NodeType::Map);
      child = chain.back()[keys[i]];
    }
    if (!child.IsMap()) {
      throw ConfigError("--set " + assignment + ": " + keys[i] + " is not a section");
    }
    chain.push_back(child);
  }
  chain.back()[keys.back()] = value;
}

// The longest checkpoint timer [min].
constexpr double kMaxCheckpointMinutes = 1e6;

FieldTable<RunConfig> MakeRunTable() {
  FieldTable<RunConfig> table;
  AddEnum(table, "success_rule", &RunConfig::success_rule, kSuccessRuleNames,
          "an episode's success: the time limit with no crash and no unreasonable action "
          "(paper), or a clear road ahead (the authors' code)");
  table
      .Add("checkpoint_every", &RunConfig::checkpoint_every,
           {"[updates] a resumable checkpoint at the first episode end after every this many",
            AtLeast(0).And("0 = none by count")})
      .Add("checkpoint_minutes", &RunConfig::checkpoint_minutes,
           {"[min] a checkpoint at the first episode end after this much wall time",
            Range(0, kMaxCheckpointMinutes).And("0 = no timer")})
      .Add("keep_checkpoints", &RunConfig::keep_checkpoints,
           {"the newest checkpoints kept", AtLeast(0).And("0 = all")})
      .Add("max_env_steps", &RunConfig::max_env_steps,
           {"[env steps] safety stop of the run", AtLeast(0).And("0 = 20 x (warmup + updates)")});
  return table;
}

const FieldTable<RunConfig>& RunFieldTable() {
  static const FieldTable<RunConfig> table = MakeRunTable();
  return table;
}

// The top-level keys besides the includes: the sections, each read by its own table.
const std::vector<KeyRow>& TopLevelRows() {
  static const std::vector<KeyRow> rows = {
      {"name", "string", "",
       Rule("a directory name: not empty, not . or .., no '/' or control characters, at most " +
            std::to_string(kMaxNameBytes) + " bytes"),
       "the run's name (default: the file's stem); the run directory is <name>-<seed>"},
      {"seed", "integer", "0", Rule("[0, 2^64 - 1]"),
       "the run seed: every random stream derives from it (--seed overrides it)"},
      {"env", "mapping", "", Any(), "the simulator: `env:` below"},
      {"agent", "mapping", "", Any(), "the learner: `agent:` below"},
      {"run", "mapping", "", Any(), "the run itself: `run:` below"},
      {"attacks", "list of mappings", "[]", Any(),
       "the attacks, each `{type: ..., ...}`, applied from the first step in list order"},
  };
  return rows;
}

}  // namespace

std::vector<KeyRow> TopLevelKeyRows() {
  std::vector<KeyRow> rows;
  static_assert(kIncludeKeys.size() == 2);
  rows.push_back({kIncludeKeys[0], "string or list of strings", "", Any(),
                  "config files merged in first, in list order (paths relative to this file); "
                  "this file's keys override theirs"});
  rows.push_back(
      {kIncludeKeys[1], "string or list of strings", "", Any(),
       "more files merged in the same way, after those of " + std::string(kIncludeKeys[0])});
  for (const KeyRow& row : TopLevelRows()) rows.push_back(row);
  return rows;
}

std::vector<KeyRow> RunKeyRows() { return RunFieldTable().Rows(RunConfig{}); }

YAML::Node LoadMergedYaml(const fs::path& file, const std::vector<std::string>& overrides) {
  YAML::Node root = LoadConfigTree(file);
  for (const std::string& assignment : overrides) ApplyOverride(root, assignment);
  return root;
}

namespace {

// The section `key` of `root`, or a null node when it is absent.
YAML::Node SectionOrNull(const YAML::Node& root, const char* key) {
  const YAML::Node section = root[key];
  return section.IsDefined() ? section : YAML::Node();
}

}  // namespace

ExperimentConfig LoadExperimentConfig(const fs::path& file,
                                      const std::vector<std::string>& overrides) {
  const YAML::Node root = LoadMergedYaml(file, overrides);
  ExperimentConfig config;
  config.file = file.string();
  for (const auto& entry : root) {
    const std::string key = entry.first.Scalar();
    std::vector<std::string> keys;
    for (const KeyRow& row : TopLevelRows()) keys.push_back(row.key);
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      YamlPath(config.file, key).Fail("unknown section; valid sections: " + JoinNames(keys));
    }
  }
  config.name = root["name"]
                    ? YamlCodec<std::string>::Read(root["name"], YamlPath(config.file, "name"))
                    : file.stem().string();
  if (root["seed"])
    config.seed = YamlCodec<std::uint64_t>::Read(root["seed"], YamlPath(config.file, "seed"));
  config.env = ReadEnvSection(SectionOrNull(root, "env"), config.file);
  config.agent = ReadAgentSection(SectionOrNull(root, "agent"), config.file);
  RunFieldTable().Read(SectionOrNull(root, "run"), YamlPath(config.file, "run"), config.run);
  if (config.run.checkpoint_every < 0) {
    YamlPath(config.file, "run.checkpoint_every").Fail("must be >= 0 (0 = by wall time only)");
  }
  if (!(config.run.checkpoint_minutes >= 0.0 &&
        config.run.checkpoint_minutes <= kMaxCheckpointMinutes)) {
    YamlPath(config.file, "run.checkpoint_minutes").Fail("must be in [0, 1e6] (0 = no timer)");
  }
  if (config.run.keep_checkpoints < 0) {
    YamlPath(config.file, "run.keep_checkpoints").Fail("must be >= 0 (0 = keep all)");
  }
  if (config.run.max_env_steps < 0) {
    YamlPath(config.file, "run.max_env_steps").Fail("must be >= 0 (0 = automatic)");
  }
  config.attacks = ReadAttacksSection(SectionOrNull(root, "attacks"), config.file);
  CheckExperiment(config);
  return config;
}

Json ExperimentToJson(const ExperimentConfig& config) {
  Json out = Json::object();
  out["name"] = config.name;
  out["seed"] = config.seed;
  out["env"] = EnvSectionToJson(config.env);
  out["agent"] = AgentFieldTable().Write(config.agent);
  out["run"] = RunFieldTable().Write(config.run);
  // Left out when empty, so that configs without attacks resolve exactly as before.
  if (!config.attacks.empty()) out["attacks"] = AttacksToJson(config.attacks);
  return out;
}

}  // namespace fullcycle::lib
