// Config look-up: paths, the shipped configs next to the binary, old names, the listing.
#include "lib/config_lookup.h"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <system_error>

#include "lib/yaml_fields.h"

namespace fullcycle::lib {
namespace {

namespace fs = std::filesystem;

// The paper's Table 2: algorithm x attack setting, one config `<algorithm>_<setting>.yaml` per
// cell at the top of configs/. The textbook-DQN versions are variants/textbook_<cell>.yaml.
constexpr std::array<const char*, 3> kAlgorithms = {"dqn", "ddqn", "dueling"};
constexpr std::array<const char*, 5> kSettings = {"none", "observation", "action", "reward",
                                                  "fullcycle"};
constexpr const char* kVariantPrefix = "variants/textbook_";
constexpr const char* kPartsDir = "parts";

// An old config name and what it became.
struct OldName {
  std::string old_name;  // relative to the configs directory
  std::string new_name;
};

// The textbook variant of `algorithm` without an attack, as configs/ names it now.
std::string VariantNone(const std::string& algorithm) {
  return kVariantPrefix + algorithm + "_none.yaml";
}

// The preset of a Table 2 cell.
std::string CellFile(const std::string& algorithm, const std::string& setting) {
  return algorithm + "_" + setting + ".yaml";
}

// Before, configs/ held textbook-DQN configs (dqn.yaml, dqn_action.yaml, ... on defaults.yaml)
// and configs/paper/ the paper's cells.
std::vector<OldName> OldNames() {
  std::vector<OldName> names = {{"defaults.yaml", std::string(kVariantPrefix) + "base.yaml"}};
  for (const std::string algorithm : kAlgorithms) {
    names.push_back({algorithm + ".yaml", VariantNone(algorithm)});
    for (const std::string setting : kSettings) {
      const std::string cell = CellFile(algorithm, setting);
      names.push_back({std::string("paper/").append(cell), cell});
    }
  }
  return names;
}

// `name` ends in the path `tail` (whole components): "configs/dqn.yaml" ends in "dqn.yaml".
bool EndsInPath(const std::string& name, const std::string& tail) {
  return name == tail || (name.size() > tail.size() && name.ends_with(tail) &&
                          name[name.size() - tail.size() - 1] == '/');
}

std::optional<OldName> OldNameOf(const std::string& name) {
  for (const OldName& old : OldNames()) {
    if (EndsInPath(name, old.old_name)) return old;
  }
  return std::nullopt;
}

std::vector<fs::path> SearchDirs(const fs::path& exe) {
  std::vector<fs::path> dirs;
  if (const char* extra = std::getenv("FULLCYCLE_CONFIG_PATH")) {
    std::stringstream entries(extra);
    for (std::string dir; std::getline(entries, dir, ':');) {
      if (!dir.empty()) dirs.emplace_back(dir);
    }
  }
  if (!exe.empty()) dirs.push_back(ShippedConfigDir(exe));
  return dirs;
}

// `name` as a path, else in the search directories; adds where it looked to `looked`.
std::optional<fs::path> Locate(const std::string& name, const fs::path& exe, std::string& looked) {
  fs::path given(name);
  std::error_code missing;  // a name too long for a path is missing too
  if (fs::exists(given, missing)) return given;
  if (given.is_absolute()) return std::nullopt;
  for (const fs::path& dir : SearchDirs(exe)) {
    fs::path candidate = dir / given;
    if (fs::exists(candidate, missing)) return candidate;
    looked += (looked.empty() ? "" : ", ") + candidate.lexically_normal().string();
  }
  return std::nullopt;
}

}  // namespace

fs::path ExecutablePath(const char* argv0) {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  return error ? fs::path(argv0 == nullptr ? "" : argv0) : self;
}

fs::path ShippedConfigDir(const fs::path& exe) {
  return (exe.parent_path() / ".." / "share" / "fullcycle" / "configs").lexically_normal();
}

FoundConfig FindConfig(const std::string& name, const fs::path& exe) {
  std::string looked;
  if (const auto found = Locate(name, exe, looked)) return {*found, ""};
  std::string renamed;
  if (const auto old = OldNameOf(name)) {
    const std::string new_name = name.substr(0, name.size() - old->old_name.size()) + old->new_name;
    std::string also_looked;
    if (const auto found = Locate(new_name, exe, also_looked)) {
      return {*found, name + " was renamed to " + new_name + "; using that"};
    }
    renamed = " (" + old->old_name + " was renamed to " + old->new_name + ")";
  }
  throw ConfigError(name + ": no such config file" + renamed +
                    (looked.empty() ? std::string() : "; also looked in: " + looked));
}

std::string ConfigDescription(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line) || !line.starts_with("#")) return "";
  const std::size_t start = line.find_first_not_of("# ");
  return start == std::string::npos ? "" : line.substr(start);
}

std::vector<ConfigListing> ListConfigs(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code error;
  for (auto it = fs::recursive_directory_iterator(dir, error);
       !error && it != fs::recursive_directory_iterator(); it.increment(error)) {
    const fs::path relative = it->path().lexically_relative(dir);
    if (it->is_directory() && relative == kPartsDir) {
      it.disable_recursion_pending();
    } else if (it->path().extension() == ".yaml") {
      files.push_back(relative);
    }
  }
  if (error) throw ConfigError(dir.string() + ": cannot list the configs: " + error.message());
  // The top first, then each subdirectory in name order.
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    const bool a_top = !a.has_parent_path();
    const bool b_top = !b.has_parent_path();
    return a_top != b_top ? a_top : a < b;
  });
  std::vector<ConfigListing> listing;
  for (const fs::path& file : files) {
    listing.push_back({file.generic_string(), ConfigDescription(dir / file)});
  }
  return listing;
}

}  // namespace fullcycle::lib
