// A whole experiment config: a YAML file (with `defaults:` includes and --set overrides) ->
// typed env, agent and run settings, and back to a fully resolved YAML.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "agents/agent_config.h"
#include "attacks/attack_set.h"
#include "lib/env_config_yaml.h"
#include "lib/json_text.h"
#include "lib/metrics.h"

namespace fullcycle::lib {

// Settings of the run itself.
struct RunConfig {
  SuccessRule success_rule = SuccessRule::kPaper;  // paper | clear_road
  // Resumable checkpoints, written between two episodes: at the first episode end after every
  // `checkpoint_every` updates (0: none by count) and after `checkpoint_minutes` of wall time
  // (0: none by time); the newest `keep_checkpoints` are kept (0: all).
  std::int64_t checkpoint_every = 10000;  // [updates]
  double checkpoint_minutes = 10.0;       // [min]
  std::int64_t keep_checkpoints = 2;
  std::int64_t max_env_steps = 0;  // [steps] safety stop; 0 = 20 x (warmup + updates)
};

struct ExperimentConfig {
  std::string file;        // the config file it was read from
  std::string name;        // run name: `name:` or the file's stem
  std::uint64_t seed = 0;  // the run seed; every random stream derives from it
  EnvSection env;
  agents::AgentConfig agent;
  RunConfig run;
  // The attacks, applied from the first step: env decorators composed in list order, the
  // observation attacks in list order; entry i draws from AttackSeed(seed, i).
  std::vector<attacks::AttackConfig> attacks;
};

// Reads `file`, its `defaults:` (or `base:`) includes (a file name or a list, relative to the
// including file, merged base first), then applies `overrides` ("key.path=value", the value in
// YAML syntax). Throws ConfigError naming the file and key path of the first bad input.
ExperimentConfig LoadExperimentConfig(const std::filesystem::path& file,
                                      const std::vector<std::string>& overrides = {});

// The merged YAML tree of `file` with its includes and overrides (before typed reading).
YAML::Node LoadMergedYaml(const std::filesystem::path& file,
                          const std::vector<std::string>& overrides = {});

// The fully resolved config (every default filled in) as JSON, loadable again as a config.
Json ExperimentToJson(const ExperimentConfig& config);

// The documented top-level keys (the includes, name, seed and the sections) and those of `run:`.
std::vector<KeyRow> TopLevelKeyRows();
std::vector<KeyRow> RunKeyRows();

}  // namespace fullcycle::lib
