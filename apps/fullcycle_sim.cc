// fullcycle-sim: replays a seeded action sequence on the native highway-v0 / highway-fast-v0 and
// writes the trajectory as JSON lines in the schema of highway-env's recordings.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <cstdint>
#include <exception>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "apps/cli_checks.h"
#include "env/certified_pow.h"
#include "env/config.h"
#include "lib/attack_config_yaml.h"
#include "lib/env_config_yaml.h"
#include "lib/replay.h"
#include "lib/trajectory_file.h"
#include "lib/yaml_fields.h"

namespace {

namespace lib = fullcycle::lib;

constexpr int kExitFailure = 1;        // an unexpected error (a bug)
using fullcycle::apps::kExitBadInput;  // a bad flag, config, action or file

struct Options {
  std::string replay_file;
  std::string config_file;
  std::string preset;
  std::string seed_text;
  std::string actions;
  int episodes = 1;
  std::optional<int> steps;
  bool continue_after_done = false;
  std::string out;
};

// Parses a seed: a decimal integer in [0, 2^64 - 1]. Throws ReplayError.
std::uint64_t ParseSeed(const std::string& text) {
  std::uint64_t seed = 0;
  const auto [ptr, error] = std::from_chars(text.data(), text.data() + text.size(), seed);
  if (text.empty() || error != std::errc() || ptr != text.data() + text.size()) {
    throw lib::ReplayError("--seed: expected an integer in [0, 18446744073709551615], got \"" +
                           text + "\"");
  }
  return seed;
}

// Parses "1,3,0,..." into actions 0..4. Throws ReplayError naming the bad item.
std::vector<int> ParseActions(const std::string& text) {
  std::vector<int> actions;
  std::size_t begin = 0;
  for (std::size_t item = 1;; ++item) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    std::string_view token(text.data() + begin, end - begin);
    while (!token.empty() && token.front() == ' ') token.remove_prefix(1);
    while (!token.empty() && token.back() == ' ') token.remove_suffix(1);
    int action = -1;
    const auto [ptr, error] = std::from_chars(token.data(), token.data() + token.size(), action);
    if (token.empty() || error != std::errc() || ptr != token.data() + token.size() || action < 0 ||
        action >= fullcycle::env::kNumActions) {
      throw lib::ReplayError("--actions: item " + std::to_string(item) + " is \"" +
                             std::string(token) + "\"; actions are " + lib::ActionList());
    }
    actions.push_back(action);
    if (end == text.size()) return actions;
    begin = end + 1;
  }
}

lib::EnvSection LoadEnv(const Options& options) {
  const std::optional<std::string> preset =
      options.preset.empty() ? std::nullopt : std::optional<std::string>(options.preset);
  if (!options.config_file.empty()) return lib::LoadEnvSection(options.config_file, preset);
  return lib::ReadEnvSection(YAML::Node(), "--preset", preset);
}

// What to replay: a trajectory file's replay block, or the env, seed and actions of the flags.
lib::ReplaySpec SpecOf(const Options& options) {
  if (!options.replay_file.empty()) return lib::ReadTrajectoryFile(options.replay_file).replay;
  lib::ReplaySpec spec;
  spec.env = LoadEnv(options);
  spec.seed = ParseSeed(options.seed_text);
  spec.episodes = options.episodes;
  spec.steps = options.steps.value_or(lib::StepsToTruncation(spec.env.config));
  spec.continue_after_done = options.continue_after_done;
  spec.actions = ParseActions(options.actions);
  if (!options.config_file.empty()) {
    spec.attacks = lib::LoadAttacksSection(options.config_file);
    lib::CheckAttacksFitEnv(spec.attacks, spec.env.config, options.config_file);
  }
  return spec;
}

void Run(const Options& options) {
  const lib::ReplaySpec spec = SpecOf(options);
  lib::ValidateReplaySpec(spec);

  lib::TrajectoryWriter writer(options.out);
  writer.WriteHeader(spec);
  std::size_t steps = 0;
  lib::Replay(spec, [&](const lib::TrajectoryRecord& record) {
    writer.Write(record);
    steps += record.type == lib::RecordType::kStep ? 1 : 0;
  });
  writer.Commit();
  if (steps < spec.actions.size()) {
    spdlog::warn("used {} of the {} actions given", steps, spec.actions.size());
  }
  spdlog::info("wrote {}: {} episode(s), {} step(s)", options.out, spec.episodes, steps);
}

void AddOptions(CLI::App& app, Options& options) {
  auto* replay = app.add_option("--replay", options.replay_file,
                                "trajectory file (JSON lines, e.g. a highway-env recording) whose "
                                "header's replay block gives the env, seed, actions, episodes and "
                                "steps: replays it again, instead of the flags below")
                     ->check(CLI::ExistingFile);
  app.add_option("--config", options.config_file,
                 "YAML (or JSON) file whose `env:` section sets the preset and overrides its "
                 "keys (highway-env names: lanes_count, vehicles_count, simulation_frequency, "
                 "policy_frequency, duration, observation: {...}, ...)")
      ->check(CLI::ExistingFile)
      ->excludes(replay);
  app.add_option("--preset", options.preset,
                 "env id whose defaults apply; overrides the config's `preset` "
                 "[default: the config's, else highway-v0]")
      ->check(CLI::IsMember(fullcycle::env::PresetNames()))
      ->excludes(replay);
  app.add_option("--seed", options.seed_text,
                 "seed of the first reset (0 to 2^64 - 1); later episodes reset unseeded, "
                 "continuing the random stream (required without --replay)")
      ->type_name("UINT64")
      ->excludes(replay);
  app.add_option("--actions", options.actions,
                 "comma-separated actions consumed in order across episodes: " + lib::ActionList() +
                     " (required without --replay)")
      ->excludes(replay);
  app.add_option("--episodes", options.episodes, "number of episodes (resets)")
      ->check(fullcycle::apps::PositiveInteger())
      ->capture_default_str()
      ->excludes(replay);
  app.add_option("--steps", options.steps,
                 "max env steps per episode [default: the config's duration in steps, i.e. "
                 "where highway-env truncates]")
      ->check(fullcycle::apps::PositiveInteger())
      ->excludes(replay);
  app.add_flag("--continue-after-done", options.continue_after_done,
               "keep stepping after terminated/truncated until --steps (then exactly "
               "episodes x steps actions are needed)")
      ->excludes(replay);
  app.add_option("--out", options.out,
                 "output trajectory file (JSON lines); written to a "
                 "temporary file and renamed, never left partial")
      ->required();
}

// Parses the flags and runs; returns the exit code.
int Main(int argc, char** argv) {
  CLI::App app(
      "Replays a seeded action sequence on the native highway-env 1.12.1 highway-v0 / "
      "highway-fast-v0 and writes every reset and step (observation, reward, flags, info, RNG "
      "state, every vehicle's state) as JSON lines in the schema of highway-env's recordings. "
      "Each episode ends at terminated or truncated (or runs to --steps with "
      "--continue-after-done). --replay takes all of it from a trajectory file instead. Exit "
      "code 2 on bad input.",
      "fullcycle-sim");
  Options options;
  AddOptions(app, options);
  if (const auto code = fullcycle::apps::ParseFlags(app, argc, argv, "fullcycle-sim")) return *code;
  for (const char* flag : {"--seed", "--actions"}) {
    if (options.replay_file.empty() && app.count(flag) == 0) {
      std::cerr << "fullcycle-sim: " << flag << " is required without --replay (see --help)\n";
      return kExitBadInput;
    }
  }
  spdlog::set_default_logger(spdlog::stderr_color_mt("fullcycle-sim"));
  spdlog::set_pattern("%n: %v");
  // A bad FULLCYCLE_POW_KERNEL is bad input, reported before any output is written.
  if (const auto code = fullcycle::apps::CheckPowKernelVariable("fullcycle-sim")) return *code;
  try {
    Run(options);
  } catch (const lib::ConfigError& error) {
    std::cerr << "fullcycle-sim: " << error.what() << "\n";
    return kExitBadInput;
  } catch (const lib::ReplayError& error) {
    std::cerr << "fullcycle-sim: " << error.what() << "\n";
    return kExitBadInput;
  } catch (const lib::TrajectoryFileError& error) {
    std::cerr << "fullcycle-sim: " << error.what() << "\n";
    return kExitBadInput;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& error) {
    std::cerr << "fullcycle-sim: internal error: " << error.what() << "\n";
  } catch (...) {
    std::cerr << "fullcycle-sim: internal error\n";
  }
  return kExitFailure;
}
