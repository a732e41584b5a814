// Validation of an observation attack's options.
#include "attacks/observation_attack_config.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace fullcycle::attacks {

void Validate(const ObservationAttackConfig& c, const char* where) {
  const std::string at(where);
  if (!std::isfinite(c.eps) || c.eps < 0.0) throw std::invalid_argument(at + ".eps: must be >= 0");
  if (!(c.probability >= 0.0 && c.probability <= 1.0)) {
    throw std::invalid_argument(at + ".probability: must be in [0, 1]");
  }
  if (c.pgd_steps < 1) throw std::invalid_argument(at + ".pgd_steps: must be >= 1");
  if (!std::isfinite(c.pgd_step_size) || c.pgd_step_size <= 0.0) {
    throw std::invalid_argument(at + ".pgd_step_size: must be > 0");
  }
}

}  // namespace fullcycle::attacks
