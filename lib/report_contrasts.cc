// Differences between the attack settings of one algorithm, with Welch intervals.
#include "lib/report_contrasts.h"

#include <cstdio>

#include "lib/csv.h"
#include "lib/report_stats.h"
#include "lib/report_tables.h"

namespace fullcycle::lib {
namespace {

const std::vector<std::string>& ContrastMetrics() {
  static const std::vector<std::string> metrics = {"alp", "asp", "rr", "sr"};
  return metrics;
}

std::vector<double> SeedValues(const CellRuns& cell, const std::string& metric) {
  std::vector<double> values;
  for (const RunRecord* run : cell.finished) values.push_back(*MetricValue(*run->summary, metric));
  return values;
}

std::string DifferenceText(const Difference& d) {
  char text[96];
  if (!d.ci95) {
    std::snprintf(text, sizeof text, "%+.2f", d.diff);
  } else {
    const bool nonzero = d.diff - *d.ci95 > 0.0 || d.diff + *d.ci95 < 0.0;
    std::snprintf(text, sizeof text, "%s%+.2f ± %.2f%s", nonzero ? "**" : "", d.diff, *d.ci95,
                  nonzero ? "**" : "");
  }
  return text;
}

// The (a, b) pairs of an algorithm's settings with finished runs, a before b in the paper's order.
std::vector<std::pair<std::string, std::string>> SettingPairs(
    const std::map<CellKey, CellRuns>& cells, const std::string& algorithm) {
  std::vector<std::string> present;
  for (const auto& setting : NamesInOrder<&CellKey::second>(cells, PaperSettings())) {
    const auto it = cells.find({algorithm, setting});
    if (it != cells.end() && !it->second.finished.empty()) present.push_back(setting);
  }
  std::vector<std::pair<std::string, std::string>> pairs;
  for (std::size_t i = 0; i < present.size(); ++i) {
    for (std::size_t j = i + 1; j < present.size(); ++j) pairs.push_back({present[j], present[i]});
  }
  return pairs;
}

}  // namespace

void WriteContrasts(const std::map<CellKey, CellRuns>& cells, const ReportOptions& options) {
  std::ofstream md = OpenReportFile(options.out_dir / "contrasts.md");
  CsvWriter csv((options.out_dir / "contrasts.csv").string(),
                {"algorithm", "setting", "minus_setting", "metric", "n", "minus_n", "diff", "ci95",
                 "dof", "excludes_zero"});
  md << "# Differences between attack settings\n\n"
     << "Per algorithm, setting A minus setting B: the difference of the seeds' means of each "
        "metric ± Welch's 95% half-width (Satterthwaite's degrees of freedom, rounded down); "
        "**bold** where the interval excludes 0. SR and RR here are means of the seeds' rates "
        "(table.md pools them). ASP in m/s, RR and SR in percentage points.\n";
  for (const auto& algorithm : NamesInOrder<&CellKey::first>(cells, PaperAlgorithms())) {
    const auto pairs = SettingPairs(cells, algorithm);
    if (pairs.empty()) continue;
    md << "\n## " << AlgorithmLabel(algorithm) << "\n\n| A - B | ALP | ASP | RR | SR |\n"
       << "|---|---:|---:|---:|---:|\n";
    for (const auto& [a, b] : pairs) {
      const CellRuns& ca = cells.at({algorithm, a});
      const CellRuns& cb = cells.at({algorithm, b});
      md << "| " << SettingLabel(a) << " - " << SettingLabel(b) << " |";
      for (const auto& metric : ContrastMetrics()) {
        const Difference d = WelchDifference(SeedValues(ca, metric), SeedValues(cb, metric));
        md << " " << DifferenceText(d) << " |";
        csv.Add(algorithm).Add(a).Add(b).Add(metric);
        csv.Add(static_cast<std::int64_t>(ca.finished.size()));
        csv.Add(static_cast<std::int64_t>(cb.finished.size()));
        csv.Add(d.diff).Add(d.ci95).Add(d.ci95 ? std::optional<double>(d.dof) : std::nullopt);
        csv.Add(d.ci95 ? std::optional<std::int64_t>(std::abs(d.diff) > *d.ci95) : std::nullopt);
        csv.EndRow();
      }
      md << "\n";
    }
  }
}

}  // namespace fullcycle::lib
