// `fullcycle-bench loop`: milliseconds per whole training iteration (env step, attacks, action,
// store, sample, update) of shipped configs, against the update alone.
#pragma once

#include <CLI/CLI.hpp>

namespace fullcycle::apps {

// Registers the `loop` subcommand on the bench app.
void AddLoopBenchCommand(CLI::App& app);

}  // namespace fullcycle::apps
