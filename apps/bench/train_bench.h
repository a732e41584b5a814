// `fullcycle-bench train`: milliseconds per learner update, this project's fused update against
// the textbook LibTorch update of the same math, for DQN, Double DQN and Dueling DQN.
#pragma once

#include <CLI/CLI.hpp>

namespace fullcycle::apps {

// Registers the `train` subcommand on the bench app.
void AddTrainBenchCommand(CLI::App& app);

}  // namespace fullcycle::apps
