// Every config key the loader accepts, from its key tables: `fullcycle-train --list-keys`, the
// generated part of docs/configuration.md.
#pragma once

#include <string>

namespace fullcycle::lib {

// Markdown: one table per section (the top level, `env:`, `agent:`, `run:`, each attack type)
// with each key's type, default, allowed values and meaning.
std::string ConfigKeysMarkdown();

}  // namespace fullcycle::lib
