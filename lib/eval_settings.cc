// The test-time settings of the robustness matrix.
#include "lib/eval_settings.h"

namespace fullcycle::lib {

const std::vector<TestSetting>& TestSettings() {
  static const std::string fgsm_ce =
      "{type: observation, method: fgsm, loss: cross_entropy, eps: 0.05, clip: false}";
  static const std::string obstacles =
      "{type: action, lambda: 2, mu: 300, sigma: 120, d_min: 60, d_max: 600}";
  static const std::vector<TestSetting> settings = {
      {"none", "no attack", "[]"},
      {"fgsm_ce", "FGSM eps 0.05, cross-entropy loss", "[" + fgsm_ce + "]"},
      {"fgsm_negq", "FGSM eps 0.05, loss -max Q (the authors')",
       "[{type: observation, method: fgsm, loss: neg_max_q, eps: 0.05, clip: false}]"},
      {"uniform", "random signs of the same eps 0.05 (no gradient)",
       "[{type: observation, method: uniform, eps: 0.05, clip: false}]"},
      {"action", "the paper's obstacles", "[" + obstacles + "]"},
      {"obs_action", "FGSM cross-entropy and the obstacles",
       "[" + obstacles + ", " + fgsm_ce + "]"},
  };
  return settings;
}

}  // namespace fullcycle::lib
