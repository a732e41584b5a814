// The test-time robustness matrix of one run directory.
#include "lib/eval_matrix.h"

#include <stdexcept>

#include "lib/csv.h"
#include "lib/evaluate.h"
#include "lib/experiment_config.h"
#include "lib/runner.h"

namespace fullcycle::lib {
namespace fs = std::filesystem;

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
