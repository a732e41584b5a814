// Rules of an experiment config that span its sections.
#pragma once

#include <cstddef>

#include "lib/experiment_config.h"

namespace fullcycle::lib {

// The longest run name [bytes]: with "-<seed>" it stays a valid directory name (255 bytes).
inline constexpr std::size_t kMaxNameBytes = 200;

// Checks what no single section can: the run name (it names the run directory), the attacks
// against the env they wrap, and the agent's size for the env's observation. Throws ConfigError
// naming the file and key path.
void CheckExperiment(const ExperimentConfig& config);

}  // namespace fullcycle::lib
