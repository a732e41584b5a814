// The test-time robustness matrix of one run directory.
#include "lib/eval_matrix.h"

#include <stdexcept>

#include "lib/csv.h"
#include "lib/evaluate.h"
#include "lib/experiment_config.h"
#include "lib/runner.h"

namespace fullcycle::lib {
namespace fs = std::filesystem;

const std::vector<TestSetting>& TestSettings() {
  static const std::string kFgsmCe =
      "{type: observation, method: fgsm, loss: cross_entropy, eps: 0.05, clip: false}";
  static const std::string kAction =
      "{type: action, lambda: 2, mu: 300, sigma: 120, d_min: 60, d_max: 600}";
  static const std::vector<TestSetting> settings = {
      {"none", "no attack", "[]"},
      {"fgsm_ce", "FGSM eps 0.05, cross-entropy loss", "[" + kFgsmCe + "]"},
      {"fgsm_negq", "FGSM eps 0.05, loss -max Q (the authors')",
       "[{type: observation, method: fgsm, loss: neg_max_q, eps: 0.05, clip: false}]"},
      {"uniform", "random signs of the same eps 0.05 (no gradient)",
       "[{type: observation, method: uniform, eps: 0.05, clip: false}]"},
      {"action", "the paper's obstacles", "[" + kAction + "]"},
      {"obs_action", "FGSM cross-entropy and the obstacles", "[" + kAction + ", " + kFgsmCe + "]"},
  };
  return settings;
}

std::vector<std::string> EvalMatrixColumns() {
  std::vector<std::string> columns = {"test_setting", "episodes_requested", "seed"};
  for (const std::string& c : MetricColumns()) columns.push_back(c);
  return columns;
}

void EvaluateRunMatrix(const fs::path& run_dir, const EvalMatrixOptions& options) {
  const fs::path model = run_dir / "model.pt";
  if (!fs::exists(model)) {
    throw std::runtime_error(model.string() + ": missing (is the run finished?)");
  }
  const fs::path out = run_dir / kEvalMatrixFile;
  const fs::path partial = out.string() + ".partial";
  {
    CsvWriter csv(partial.string(), EvalMatrixColumns());
    for (const TestSetting& setting : TestSettings()) {
      const ExperimentConfig config =
          LoadExperimentConfig(run_dir / "config.yaml", {"attacks=" + setting.attacks_yaml});
      EvaluationOptions eval;
      eval.episodes = options.episodes;
      eval.seed = options.seed;
      eval.success_rule = config.run.success_rule;
      const RunMetrics metrics = EvaluateCheckpoint(config, model.string(), eval);
      csv.Add(setting.name).Add(options.episodes).Add(static_cast<std::int64_t>(options.seed));
      AddMetricCells(csv, metrics);
      csv.EndRow();
    }
  }
  fs::rename(partial, out);
}

}  // namespace fullcycle::lib
