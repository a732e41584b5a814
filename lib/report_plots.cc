// fullcycle-report's plots: curves/*.dat, fig4.gp and the PNGs gnuplot makes from them.
#include "lib/report_plots.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "lib/report_tables.h"

namespace fullcycle::lib {
namespace fs = std::filesystem;
namespace {

// Per algorithm, its curves' (setting, data file) in the paper's order of settings.
using CurveFiles = std::map<std::string, std::vector<std::pair<std::string, std::string>>>;

// A panel's metric: its name, its column in the data files, its title.
struct PlotMetric {
  const char* name;
  int column;
  const char* title;
};
constexpr PlotMetric kPlotMetrics[] = {{"reward", 2, "Reward per episode"},
                                       {"loss", 3, "Mean loss per episode"},
                                       {"speed", 4, "Mean speed per episode [m/s]"}};

// The authors' Draw.py colours per setting (docs/authors-code.md §6).
const char* SettingColour(const std::string& setting) {
  if (setting == "none") return "#77AE43";
  if (setting == "reward") return "#edb021";
  if (setting == "observation") return "#1072BD";
  if (setting == "action") return "#d7592c";
  if (setting == "fullcycle") return "#7f318d";
  return "#555555";
}

std::string CurveFileName(const CellKey& key) {
  std::string name = key.first + "_" + key.second;
  std::replace_if(
      name.begin(), name.end(), [](char c) { return c == ':' || c == '+'; }, '-');
  return "curves/" + name + ".dat";
}

// Shell single-quoting.
std::string Quote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// One cell's curve data file: a comment header, then "episode reward loss speed" rows.
void WriteCurveFile(const fs::path& file, const CellKey& key, const CellRuns& cell,
                    const std::vector<EpisodePoint>& curve, int smooth) {
  std::ofstream dat = OpenReportFile(file);
  dat << "# " << AlgorithmLabel(key.first) << " x " << SettingLabel(key.second) << ": mean of "
      << cell.finished.size() << " seed(s), trailing mean over " << smooth
      << " episodes\n# episode reward loss speed\n";
  for (std::size_t i = 0; i < curve.size(); ++i) {
    dat << i << " " << curve[i].reward << " " << curve[i].loss << " " << curve[i].speed << "\n";
  }
}

// Writes curves/*.dat for every cell with a curve; their files per algorithm, sorted.
CurveFiles WriteCurveData(const std::map<CellKey, CellRuns>& cells, const ReportOptions& options) {
  fs::create_directories(options.out_dir / "curves");
  CurveFiles files;
  for (const auto& [key, cell] : cells) {
    const std::vector<EpisodePoint> curve = CellCurve(cell, options.smooth);
    if (curve.empty()) continue;
    const std::string file = CurveFileName(key);
    WriteCurveFile(options.out_dir / file, key, cell, curve, options.smooth);
    files[key.first].push_back({key.second, file});
  }
  const auto& order = PaperSettings();
  auto rank = [&order](const std::string& setting) {
    return std::find(order.begin(), order.end(), setting) - order.begin();
  };
  for (auto& [algorithm, entries] : files) {
    std::stable_sort(entries.begin(), entries.end(), [&rank](const auto& a, const auto& b) {
      return rank(a.first) < rank(b.first);
    });
  }
  return files;
}

// A gnuplot "plot" line of one algorithm's curves, one per setting, from the given column.
std::string PlotLine(const std::vector<std::pair<std::string, std::string>>& entries, int column) {
  std::string line = "plot ";
  bool first = true;
  for (const auto& [setting, file] : entries) {
    line += std::string(first ? "" : ", ") + "'" + file + "' using 1:" + std::to_string(column) +
            " with lines lw 2 lc rgb '" + SettingColour(setting) + "' title '" +
            SettingLabel(setting) + "'";
    first = false;
  }
  return line + "\n";
}

// One panel: title, y label, scale (the loss on a log scale: its first episodes are orders
// larger) and the plot line.
void WritePanel(std::ostream& gp, const CurveFiles& files, const std::string& algorithm,
                const PlotMetric& metric, const char* ylabel) {
  gp << "set title '" << AlgorithmLabel(algorithm) << ": " << metric.title << "'\nset ylabel '"
     << ylabel << "'\n"
     << (std::string(metric.name) == "loss" ? "set logscale y\n" : "unset logscale y\n")
     << PlotLine(files.at(algorithm), metric.column);
}

// fig4.gp: a PNG per (algorithm, metric), then fig4.png with all panels (columns in Table 2's
// order of algorithms); the PNGs it makes are added to `pngs`.
void WriteGnuplotScript(const fs::path& file, const CurveFiles& files,
                        const std::vector<std::string>& algorithms, const std::string& terminal,
                        const fs::path& out_dir, std::vector<fs::path>& pngs) {
  std::ofstream gp = OpenReportFile(file);
  gp << "# Fig. 4-style learning curves; run `gnuplot fig4.gp` in this directory.\n"
     << "set key outside top center horizontal\nset grid\nset xlabel 'Episode (after warm-up)'\n";
  for (const auto& algorithm : algorithms) {
    for (const auto& metric : kPlotMetrics) {
      const std::string png = "curves/" + algorithm + "_" + metric.name + ".png";
      gp << "set terminal " << terminal << " size 800,500\nset output '" << png << "'\n";
      WritePanel(gp, files, algorithm, metric, metric.title);
      gp << "unset output\n";
      pngs.push_back(out_dir / png);
    }
  }
  gp << "set terminal " << terminal << " size " << 600 * algorithms.size() << ",1200\n"
     << "set output 'fig4.png'\nset multiplot layout 3," << algorithms.size() << "\n";
  for (const auto& metric : kPlotMetrics) {
    for (const auto& algorithm : algorithms) WritePanel(gp, files, algorithm, metric, metric.name);
  }
  gp << "unset multiplot\nunset output\n";
  pngs.push_back(out_dir / "fig4.png");
}

}  // namespace

void WriteCurves(const std::map<CellKey, CellRuns>& cells, const ReportOptions& options,
                 ReportSummary& summary) {
  const CurveFiles files = WriteCurveData(cells, options);
  if (files.empty()) {
    summary.plot_problem = "no finished run with post-warm-up episodes";
    return;
  }
  std::vector<std::string> algorithms;
  for (const auto& name : NamesInOrder<&CellKey::first>(cells, PaperAlgorithms())) {
    if (files.count(name)) algorithms.push_back(name);
  }
  WriteGnuplotScript(options.out_dir / "fig4.gp", files, algorithms, PngTerminal(options),
                     options.out_dir, summary.pngs);
  summary.plot_problem = RunGnuplotScript(options, "fig4.gp");
  if (!summary.plot_problem.empty()) summary.pngs.clear();
}

std::string RunGnuplotScript(const ReportOptions& options, const std::string& script) {
  if (!options.plots) return "plots not requested (--no-plots)";
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    return "gnuplot not found (install gnuplot-nox); " + script + " and its data written";
  }
  const std::string command = "cd " + Quote(options.out_dir.string()) + " && gnuplot " +
                              Quote(script) + " >> gnuplot.log 2>&1";
  if (std::system(command.c_str()) != 0) {
    return "gnuplot " + script + " failed, see " + (options.out_dir / "gnuplot.log").string();
  }
  return "";
}

std::string PngTerminal(const ReportOptions& options) {
  const bool cairo =
      options.plots && std::system("gnuplot -e 'set terminal pngcairo' >/dev/null 2>&1") == 0;
  return cairo ? "pngcairo" : "png";
}

std::vector<EpisodePoint> CellCurve(const CellRuns& cell, int window) {
  std::size_t length = 0;
  bool first = true;
  for (const RunRecord* run : cell.finished) {
    length = first ? run->episodes.size() : std::min(length, run->episodes.size());
    first = false;
  }
  std::vector<EpisodePoint> mean(length);
  for (const RunRecord* run : cell.finished) {
    for (std::size_t i = 0; i < length; ++i) {
      mean[i].reward += run->episodes[i].reward / static_cast<double>(cell.finished.size());
      mean[i].loss += run->episodes[i].loss / static_cast<double>(cell.finished.size());
      mean[i].speed += run->episodes[i].speed / static_cast<double>(cell.finished.size());
    }
  }
  std::vector<EpisodePoint> smooth(length);
  EpisodePoint sum;
  const auto w = static_cast<std::size_t>(std::max(window, 1));
  for (std::size_t i = 0; i < length; ++i) {
    sum.reward += mean[i].reward;
    sum.loss += mean[i].loss;
    sum.speed += mean[i].speed;
    if (i >= w) {
      sum.reward -= mean[i - w].reward;
      sum.loss -= mean[i - w].loss;
      sum.speed -= mean[i - w].speed;
    }
    const double n = static_cast<double>(std::min(i + 1, w));
    smooth[i].reward = sum.reward / n;
    smooth[i].loss = sum.loss / n;
    smooth[i].speed = sum.speed / n;
  }
  return smooth;
}

}  // namespace fullcycle::lib
