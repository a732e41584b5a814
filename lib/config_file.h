// Config files on disk: a bounded read of one YAML document whose mappings have plain, distinct
// keys, and its `defaults:` / `base:` includes (relative to the including file, no cycles)
// merged in, base first.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstddef>
#include <filesystem>

namespace fullcycle::lib {

// The top-level keys naming the files a config includes (one name or a list), read first.
inline constexpr std::array<const char*, 2> kIncludeKeys = {"defaults", "base"};

// The largest config file read [bytes]; the shipped ones are a few kB.
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{1} << 20;
// The most include steps of one config, repeats counted (the shipped ones take at most 3).
inline constexpr int kMaxIncludes = 64;
// The deepest nesting and the most values a file may hold (aliases counted as often as used).
inline constexpr int kMaxConfigDepth = 64;
inline constexpr std::size_t kMaxConfigValues = 100000;

// Reads `file` with its includes merged in: each included file's tree first (in list order,
// `defaults` before `base`), then the file's own keys; mappings merge key by key, anything else
// is replaced. Throws ConfigError naming the file and the key path, or the line and column of
// a YAML syntax error.
YAML::Node LoadConfigTree(const std::filesystem::path& file);

}  // namespace fullcycle::lib
