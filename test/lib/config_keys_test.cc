// The key list (`fullcycle-train --list-keys`, docs/configuration.md) against the loader: every
// listed key is accepted with its listed default, every key the loader accepts is listed, and
// each listed interval is the one the loader enforces, probed at its bounds.
#include "lib/config_keys.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "lib/agent_config_yaml.h"
#include "lib/attack_config_yaml.h"
#include "lib/env_config_yaml.h"
#include "lib/experiment_config.h"
#include "test/lib/temp_dir.h"

namespace fullcycle::lib {
namespace {

// A section's rows and how a config sets one of its keys.
struct Section {
  std::string name;  // "env", "agent", "run", "attacks[type: reward]"
  std::vector<KeyRow> rows;
  std::string attack_type;  // "" for env, agent and run
};

std::vector<Section> Sections() {
  std::vector<Section> sections = {
      {"env", EnvKeyRows(), ""}, {"agent", AgentKeyRows(), ""}, {"run", RunKeyRows(), ""}};
  for (const AttackKeys& attack : AttackKeyRows()) {
    sections.push_back({"attacks[type: " + attack.type + "]", attack.rows, attack.type});
  }
  return sections;
}

// "a.b" = V as YAML flow: {a: {b: V}}.
std::string Nested(const std::string& dotted, const std::string& value) {
  std::string open;
  std::string close;
  std::stringstream parts(dotted);
  for (std::string part; std::getline(parts, part, '.');) {
    open.append("{").append(part).append(": ");
    close.append("}");
  }
  return open + value + close;
}

// A config that sets the section's key `key` to `value` (YAML text) and nothing else.
std::string ConfigSetting(const Section& section, const std::string& key,
                          const std::string& value) {
  if (section.attack_type.empty()) return section.name + ": " + Nested(key, value) + "\n";
  return "attacks: [{type: " + section.attack_type + ", " + key + ": " + value + "}]\n";
}

// The loader's verdict on a config text: "" if it loads, else the error.
std::string LoadError(const std::string& text) {
  const testing::TempDir dir;
  const std::string file = dir.File("probe.yaml");
  std::ofstream(file) << text;
  try {
    LoadExperimentConfig(file);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

TEST_CASE("every listed key has a type and a meaning, and is listed once", "[config][keys]") {
  std::vector<Section> sections = Sections();
  sections.push_back({"top level", TopLevelKeyRows(), ""});
  for (const Section& section : sections) {
    std::vector<std::string> keys;
    for (const KeyRow& row : section.rows) {
      INFO(section.name << "." << row.key);
      CHECK_FALSE(row.type.empty());
      CHECK_FALSE(row.meaning.empty());
      CHECK(row.meaning.find('\n') == std::string::npos);
      CHECK(std::find(keys.begin(), keys.end(), row.key) == keys.end());
      keys.push_back(row.key);
    }
  }
}

TEST_CASE("every listed key is accepted with its listed default", "[config][keys]") {
  for (const Section& section : Sections()) {
    for (const KeyRow& row : section.rows) {
      if (row.default_text.empty()) continue;  // no default: `type`, keys that are ignored
      INFO(section.name << "." << row.key << " = " << row.default_text);
      CHECK(LoadError(ConfigSetting(section, row.key, row.default_text)) == "");
    }
  }
}

TEST_CASE("the keys the loader accepts are the listed ones", "[config][keys]") {
  for (const Section& section : Sections()) {
    INFO(section.name);
    // The unknown-key error lists the valid keys of the section's top level.
    const std::string error = LoadError(ConfigSetting(section, "no_such_key", "1"));
    const std::string marker = "valid keys: ";
    REQUIRE(error.find(marker) != std::string::npos);
    std::vector<std::string> accepted;
    std::stringstream list(error.substr(error.find(marker) + marker.size()));
    for (std::string key; std::getline(list, key, ',');) {
      accepted.push_back(key.substr(key.find_first_not_of(' ')));
    }
    std::vector<std::string> listed;
    for (const KeyRow& row : section.rows) {
      const std::string top = row.key.substr(0, row.key.find('.'));
      if (std::find(listed.begin(), listed.end(), top) == listed.end()) listed.push_back(top);
    }
    CHECK(accepted == listed);
  }
}

// A value as YAML text: integers as digits, numbers with the shortest exact digits.
std::string Text(double value, bool integer) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  if (integer) return std::to_string(static_cast<long long>(value));
  std::ostringstream out;
  out.precision(std::numeric_limits<double>::max_digits10);
  out << value;
  return out.str();
}

// The values at and just beyond each bound of the row's interval, and the non-finite numbers
// beyond an open end, each with whether the loader must accept it.
struct Probe {
  double value;
  bool accepted;
};
std::vector<Probe> Probes(const KeyRow& row) {
  const bool integer = IsIntegerType(row.type);
  const double inf = std::numeric_limits<double>::infinity();
  const auto step = [&](double value, double towards) {
    return integer ? value + (towards > value ? 1.0 : -1.0) : std::nextafter(value, towards);
  };
  std::vector<Probe> probes;
  const Allowed& allowed = row.allowed;
  if (allowed.low) {
    const double low = *allowed.low;
    probes.push_back({low, !allowed.low_open});
    probes.push_back({allowed.low_open ? step(low, inf) : step(low, -inf), allowed.low_open});
  } else if (!integer) {
    probes.push_back({-inf, false});
  }
  if (allowed.high) {
    const double high = *allowed.high;
    probes.push_back({high, !allowed.high_open});
    probes.push_back({allowed.high_open ? step(high, -inf) : step(high, inf), allowed.high_open});
  } else if (!integer) {
    probes.push_back({inf, false});
  }
  if (!integer) probes.push_back({std::nan(""), false});
  return probes;
}

TEST_CASE("each listed interval is the one the loader enforces", "[config][keys]") {
  int probed = 0;
  for (const Section& section : Sections()) {
    for (const KeyRow& row : section.rows) {
      if (!row.allowed.has_bounds() || row.allowed.conditional) continue;
      ++probed;
      const bool list = row.type.starts_with("list of");
      for (const Probe& probe : Probes(row)) {
        std::string value = Text(probe.value, IsIntegerType(row.type));
        if (list) value = "[" + value + "]";
        INFO(section.name << "." << row.key << " = " << value << " (listed: " << AllowedText(row)
                          << ")");
        const std::string error = LoadError(ConfigSetting(section, row.key, value));
        if (probe.accepted) {
          CHECK(error == "");
        } else {
          const std::string path =
              (section.attack_type.empty() ? section.name : "attacks[0]") + "." + row.key;
          CHECK_THAT(error, Catch::Contains(path + ": "));
        }
      }
    }
  }
  CHECK(probed >= 40);  // most keys have an interval that does not depend on other keys
}

TEST_CASE("the Markdown key list has one table per section, every key in it", "[config][keys]") {
  const std::string markdown = ConfigKeysMarkdown();
  for (const char* heading :
       {"## Top level\n", "## `env:`\n", "## `agent:`\n", "## `run:`\n", "## `attacks:`\n",
        "### `type: reward`\n", "### `type: observation`\n", "### `type: action`\n"}) {
    CHECK_THAT(markdown, Catch::Contains(heading));
  }
  for (const Section& section : Sections()) {
    for (const KeyRow& row : section.rows)
      CHECK_THAT(markdown, Catch::Contains("| `" + row.key + "` |"));
  }
}

}  // namespace
}  // namespace fullcycle::lib
