// Finding configs: the shipped ones beside the binary (never in the source tree), the old names
// of renamed configs, and the listing of the shipped configs with their descriptions.
#include "lib/config_lookup.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "lib/yaml_fields.h"
#include "test/lib/temp_dir.h"

namespace fullcycle::lib {
namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

const std::vector<std::string> kAlgorithms = {"dqn", "ddqn", "dueling"};
const std::vector<std::string> kSettings = {"none", "observation", "action", "reward", "fullcycle"};

// An installed layout: <prefix>/bin/fullcycle-train (never run) and the configs directory
// <prefix>/share/fullcycle/configs, either empty or a link to the source tree's configs.
class Installed {
 public:
  explicit Installed(bool shipped_configs) {
    unsetenv("FULLCYCLE_CONFIG_PATH");
    fs::create_directories(dir_.File("prefix/bin"));
    fs::create_directories(dir_.File("prefix/share/fullcycle"));
    if (shipped_configs) {
      fs::create_directory_symlink(FULLCYCLE_CONFIGS_DIR, configs());
    } else {
      fs::create_directories(configs());
    }
  }
  fs::path exe() const { return dir_.File("prefix/bin/fullcycle-train"); }
  fs::path configs() const { return dir_.File("prefix/share/fullcycle/configs"); }
  std::string File(const std::string& name) const { return dir_.File(name); }

 private:
  testing::TempDir dir_;
};

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

std::string ErrorOf(const std::string& name, const fs::path& exe) {
  try {
    FindConfig(name, exe);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

TEST_CASE("a name is found among the configs beside the executable, not elsewhere", "[config]") {
  const Installed installed(false);
  Write(installed.configs() / "mine.yaml", "# Mine.\n");
  Write(installed.configs() / "variants" / "other.yaml", "# Other.\n");
  CHECK(ShippedConfigDir(installed.exe()) == installed.configs());
  const FoundConfig found = FindConfig("mine.yaml", installed.exe());
  CHECK(found.path == installed.configs() / "mine.yaml");
  CHECK(found.notice.empty());
  CHECK(FindConfig("variants/other.yaml", installed.exe()).path ==
        installed.configs() / "variants" / "other.yaml");
  // The source tree's configs are not looked at: smoke.yaml is not beside this binary.
  CHECK_THAT(ErrorOf("smoke.yaml", installed.exe()),
             StartsWith("smoke.yaml: no such config file; also looked in: " +
                        (installed.configs() / "smoke.yaml").string()));
  // An existing path is taken as it is.
  Write(installed.File("elsewhere/mine.yaml"), "# Elsewhere.\n");
  CHECK(FindConfig(installed.File("elsewhere/mine.yaml"), installed.exe()).path ==
        fs::path(installed.File("elsewhere/mine.yaml")));
}

TEST_CASE("FULLCYCLE_CONFIG_PATH's directories come before the shipped configs", "[config]") {
  const Installed installed(false);
  Write(installed.configs() / "mine.yaml", "# Shipped.\n");
  Write(installed.File("first/mine.yaml"), "# First.\n");
  Write(installed.File("second/other.yaml"), "# Second.\n");
  setenv("FULLCYCLE_CONFIG_PATH",
         (installed.File("first") + ":" + installed.File("second")).c_str(), 1);
  CHECK(FindConfig("mine.yaml", installed.exe()).path ==
        fs::path(installed.File("first/mine.yaml")));
  CHECK(FindConfig("other.yaml", installed.exe()).path ==
        fs::path(installed.File("second/other.yaml")));
  unsetenv("FULLCYCLE_CONFIG_PATH");
  CHECK(FindConfig("mine.yaml", installed.exe()).path == installed.configs() / "mine.yaml");
}

TEST_CASE("a config not found is one line, also for a name too long for a path", "[config]") {
  const Installed installed(false);
  for (const std::string& name : {std::string("nonexistent.yaml"), std::string(5000, 'n')}) {
    const std::string error = ErrorOf(name, installed.exe());
    CHECK_THAT(error, StartsWith(name + ": no such config file"));
    CHECK(error.find('\n') == std::string::npos);
  }
}

TEST_CASE("the paper's cells by their names; the old names of renamed configs still work",
          "[config]") {
  const Installed installed(true);
  const fs::path& configs = installed.configs();
  for (const std::string& algorithm : kAlgorithms) {
    INFO(algorithm);
    // configs/<algorithm>.yaml was the textbook-DQN config without attack.
    const FoundConfig old = FindConfig(algorithm + ".yaml", installed.exe());
    const std::string variant = "variants/textbook_" + algorithm + "_none.yaml";
    CHECK(old.path == configs / variant);
    CHECK(old.notice == algorithm + ".yaml was renamed to " + variant + "; using that");
    for (const std::string& setting : kSettings) {
      const std::string cell = algorithm + "_" + setting + ".yaml";
      INFO(cell);
      const FoundConfig found = FindConfig(cell, installed.exe());
      CHECK(found.path == configs / cell);
      // configs/paper/<cell> moved to configs/<cell>.
      const FoundConfig moved = FindConfig("paper/" + cell, installed.exe());
      CHECK(moved.path == configs / cell);
      CHECK(moved.notice == "paper/" + cell + " was renamed to " + cell + "; using that");
      CHECK(found.notice.empty());
      // The textbook-DQN config that the cell's name meant before is a variant now.
      const std::string before = "variants/textbook_" + cell;
      CHECK(fs::exists(configs / before));
      CHECK(FindConfig(before, installed.exe()).notice.empty());
    }
  }
  CHECK(FindConfig("defaults.yaml", installed.exe()).path ==
        configs / "variants" / "textbook_base.yaml");
  // A path into a configs directory is renamed alike, keeping its directory.
  const FoundConfig path = FindConfig((configs / "paper" / "dqn_none.yaml").string(), "");
  CHECK(path.path == configs / "dqn_none.yaml");
  CHECK_THAT(path.notice, Contains("was renamed to " + (configs / "dqn_none.yaml").string()));
}

TEST_CASE("an old name whose new config is missing says what it was renamed to", "[config]") {
  const Installed installed(false);
  CHECK_THAT(ErrorOf("dqn.yaml", installed.exe()),
             StartsWith("dqn.yaml: no such config file (dqn.yaml was renamed to "
                        "variants/textbook_dqn_none.yaml); also looked in: "));
}

TEST_CASE("the listing: every shipped config but parts/, each with its description", "[config]") {
  const std::vector<ConfigListing> listing = ListConfigs(FULLCYCLE_CONFIGS_DIR);
  std::vector<std::string> names;
  for (const ConfigListing& config : listing) {
    INFO(config.name);
    names.push_back(config.name);
    CHECK_FALSE(config.description.empty());
    CHECK_FALSE(config.name.starts_with("parts/"));
  }
  for (const std::string& algorithm : kAlgorithms) {
    for (const std::string& setting : kSettings) {
      const std::string cell = algorithm + "_" + setting + ".yaml";
      CHECK(std::find(names.begin(), names.end(), cell) != names.end());
      CHECK(std::find(names.begin(), names.end(), "variants/textbook_" + cell) != names.end());
    }
  }
  // The top first, then the subdirectories.
  const auto smoke = std::find(names.begin(), names.end(), "smoke.yaml");
  const auto base = std::find(names.begin(), names.end(), "variants/textbook_base.yaml");
  REQUIRE(smoke != names.end());
  REQUIRE(base != names.end());
  CHECK(smoke < base);
  CHECK(names.size() == 32);  // 15 cells, smoke.yaml, 15 textbook variants and their base
  // Every file, the fragments in parts/ included, says what it is in its first line.
  for (const auto& entry : fs::recursive_directory_iterator(FULLCYCLE_CONFIGS_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    INFO(entry.path());
    CHECK_FALSE(ConfigDescription(entry.path()).empty());
  }
}

TEST_CASE("a description is the first line's comment", "[config]") {
  const testing::TempDir dir;
  Write(dir.File("a.yaml"), "# What it is.\n# More.\nseed: 1\n");
  Write(dir.File("b.yaml"), "seed: 1  # not a description\n");
  Write(dir.File("c.yaml"), "");
  CHECK(ConfigDescription(dir.File("a.yaml")) == "What it is.");
  CHECK(ConfigDescription(dir.File("b.yaml")).empty());
  CHECK(ConfigDescription(dir.File("c.yaml")).empty());
}

}  // namespace
}  // namespace fullcycle::lib
