// `fullcycle-bench sim`: policy steps per second of the native highway model.
#pragma once

#include <CLI/CLI.hpp>

namespace fullcycle::apps {

// Registers the `sim` subcommand on the bench app.
void AddSimBenchCommand(CLI::App& app);

}  // namespace fullcycle::apps
