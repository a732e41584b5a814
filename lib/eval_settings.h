// The test-time settings of the robustness matrix (fullcycle-eval --matrix, fullcycle-report's
// eval_table.md): each a name and the attacks it evaluates a trained agent under.
#pragma once

#include <string>
#include <vector>

namespace fullcycle::lib {

// A test-time setting: its name and the `attacks:` list (YAML) it evaluates under.
struct TestSetting {
  std::string name;
  std::string description;
  std::string attacks_yaml;
};
// none, fgsm_ce, fgsm_negq, uniform, action, obs_action (FGSM cross-entropy + action), in that
// order; the observation settings use eps 0.05, the action setting the paper's obstacles.
const std::vector<TestSetting>& TestSettings();

}  // namespace fullcycle::lib
