// The key tables as Markdown.
#include "lib/config_keys.h"

#include <vector>

#include "lib/agent_config_yaml.h"
#include "lib/attack_config_yaml.h"
#include "lib/env_config_yaml.h"
#include "lib/experiment_config.h"
#include "lib/key_doc.h"

namespace fullcycle::lib {
namespace {

// `text` fit for a table cell: '|' escaped.
std::string Cell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string Code(const std::string& text) { return text.empty() ? "" : "`" + text + "`"; }

void AppendTable(std::string& out, const std::vector<KeyRow>& rows) {
  out += "| key | type | default | allowed | meaning |\n";
  out += "|---|---|---|---|---|\n";
  for (const KeyRow& row : rows) {
    out += "| " + Cell(Code(row.key)) + " | " + Cell(row.type) + " | " +
           Cell(Code(row.default_text)) + " | " + Cell(AllowedText(row)) + " | " +
           Cell(row.meaning) + " |\n";
  }
}

// "`key: value`" for each key whose default differs in `preset` from the default preset.
std::string PresetChanges(const std::string& preset) {
  const std::vector<KeyRow> base = EnvKeyRows();
  const std::vector<KeyRow> other = EnvKeyRows(preset);
  std::string changes;
  for (std::size_t i = 1; i < base.size() && i < other.size(); ++i) {  // row 0: preset
    if (base[i].default_text == other[i].default_text) continue;
    changes += (changes.empty() ? "" : ", ") + Code(base[i].key + ": " + other[i].default_text);
  }
  return changes;
}

void AppendEnv(std::string& out) {
  out += "## `env:`\n\n";
  out += "The simulator, with highway-env's key names. The defaults are those of `preset: ";
  out += std::string(kDefaultPreset) + "`";
  for (const std::string& preset : env::PresetNames()) {
    if (preset == kDefaultPreset) continue;
    out += "; `preset: " + preset + "` changes " + PresetChanges(preset);
  }
  out += ".\n\n";
  AppendTable(out, EnvKeyRows());
}

void AppendAttacks(std::string& out) {
  out += "## `attacks:`\n\n";
  out +=
      "A list of mappings, each with a `type:` and that attack's keys. The attacks act from "
      "the first step (warm-up included) in list order; entry i draws from a random stream "
      "of its own, derived from the run seed and i.\n";
  for (const AttackKeys& attack : AttackKeyRows()) {
    out += "\n### `type: " + attack.type + "`\n\n";
    AppendTable(out, attack.rows);
  }
}

}  // namespace

std::string ConfigKeysMarkdown() {
  std::string out;
  out += "## Top level\n\n";
  AppendTable(out, TopLevelKeyRows());
  out += "\n";
  AppendEnv(out);
  out += "\n## `agent:`\n\n";
  AppendTable(out, AgentKeyRows());
  out += "\n## `run:`\n\n";
  AppendTable(out, RunKeyRows());
  out += "\n";
  AppendAttacks(out);
  return out;
}

}  // namespace fullcycle::lib
