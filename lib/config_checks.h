// Rules of an experiment config that span its sections.
#pragma once

#include "lib/experiment_config.h"

namespace fullcycle::lib {

// Checks what no single section can: the run name (it names the run directory), the attacks
// against the env they wrap, and the agent's size for the env's observation. Throws ConfigError
// naming the file and key path.
void CheckExperiment(const ExperimentConfig& config);

}  // namespace fullcycle::lib
