// Finding a config by name: a path, or a name among the configs shipped with the binary (in
// <bin>/../share/fullcycle/configs, where `cmake --install` puts them and the build tree links
// them); the old names of renamed configs; and the list of the shipped configs.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace fullcycle::lib {

// A config found by FindConfig.
struct FoundConfig {
  std::filesystem::path path;
  // One line for the user when `name` is an old name: which config it was renamed to; ""
  // otherwise.
  std::string notice;
};

// The running executable (/proc/self/exe), or `argv0` where that cannot be read.
std::filesystem::path ExecutablePath(const char* argv0);

// The configs shipped with the executable `exe`: <exe's directory>/../share/fullcycle/configs.
std::filesystem::path ShippedConfigDir(const std::filesystem::path& exe);

// Finds `name`: an existing path as given (relative to the working directory); else, for a
// relative name, in the first of FULLCYCLE_CONFIG_PATH's directories (':'-separated) and
// ShippedConfigDir(exe) that holds it; else, for an old name of a renamed config, its new name
// in the same way. Throws ConfigError listing where it looked.
FoundConfig FindConfig(const std::string& name, const std::filesystem::path& exe);

// One config --config takes, by its name relative to the configs directory.
struct ConfigListing {
  std::string name;         // "dqn_fullcycle.yaml", "variants/textbook_dqn_none.yaml"
  std::string description;  // the file's first comment line
};

// The configs under `dir`, those of the top first, then by subdirectory: every .yaml file but
// the fragments in parts/ (which the paper's cells include). Throws ConfigError if `dir` cannot
// be read.
std::vector<ConfigListing> ListConfigs(const std::filesystem::path& dir);

// The text of the file's first line if it is a comment ("# Text" -> "Text"), else "".
std::string ConfigDescription(const std::filesystem::path& file);

}  // namespace fullcycle::lib
