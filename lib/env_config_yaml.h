// The `env:` section of a YAML config <-> env::HighwayConfig, with highway-env's key names.
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

#include "env/config.h"
#include "lib/json_text.h"
#include "lib/yaml_fields.h"

namespace fullcycle::lib {

// The default preset when a section names none.
inline constexpr const char* kDefaultPreset = "highway-v0";

// A resolved `env:` section: the preset it starts from and the config after every override.
struct EnvSection {
  std::string preset = kDefaultPreset;  // an env id of env::PresetNames()
  env::HighwayConfig config = env::PresetConfig(kDefaultPreset);
};

// The fields of HighwayConfig (without `preset`, which selects the defaults they override).
const FieldTable<env::HighwayConfig>& EnvFieldTable();

// The documented keys of `env:`: `preset`, then the table's with the defaults of `preset`.
std::vector<KeyRow> EnvKeyRows(const std::string& preset = kDefaultPreset);

// Reads an `env:` section (null = all defaults): `preset` picks the defaults, `preset_override`
// (e.g. a --preset flag) replaces it, every other key overrides one field; then the config is
// validated. Throws ConfigError("<file>: env.<key.path>: <problem>").
EnvSection ReadEnvSection(const YAML::Node& section, const std::string& file,
                          const std::optional<std::string>& preset_override = std::nullopt);

// Loads a YAML (or JSON) file (with its `defaults:` includes, as experiment configs have) and
// reads its top-level `env:` section; other top-level sections belong to other tools and are
// left alone. Throws ConfigError for a missing or unreadable
// file, a syntax error, a missing `env:` section or a bad value.
EnvSection LoadEnvSection(const std::string& file,
                          const std::optional<std::string>& preset_override = std::nullopt);

// The effective config with highway-env key names, every key present (no `preset`).
Json EnvConfigToJson(const env::HighwayConfig& config);
// {"preset": ..., then EnvConfigToJson}: what ReadEnvSection reads back to the same section.
Json EnvSectionToJson(const EnvSection& section);
// `env:` followed by EnvSectionToJson as YAML text: a resolved config file.
std::string EnvSectionToYamlText(const EnvSection& section);

}  // namespace fullcycle::lib
