// fullcycle-view: turns trajectory files (agent recordings of fullcycle-eval --record and
// fullcycle-train --record-every, fullcycle-sim outputs, highway-env recordings) into one
// self-contained HTML page that plays their episodes top-down.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "apps/cli_checks.h"
#include "lib/episode_view.h"
#include "lib/trajectory_lines.h"
#include "lib/view_page.h"

namespace {

namespace lib = fullcycle::lib;

constexpr int kExitFailure = 1;

int Run(const std::vector<std::string>& inputs, const std::string& out, std::string title) {
  const std::vector<std::string> files = lib::ExpandViewPaths(inputs);
  const lib::ViewData data = lib::ReadViewData(files);
  if (data.episodes() == 0) {
    std::fprintf(stderr, "fullcycle-view: no episode (no reset record) in the %zu file(s) given\n",
                 files.size());
    return fullcycle::apps::kExitBadInput;
  }
  if (title.empty()) {
    title = files.size() == 1 ? files.front() : std::to_string(files.size()) + " files";
  }
  const std::string page = lib::ViewPage(data.json(), title);
  lib::WriteFileAtomically(out, page);
  std::printf("fullcycle-view: %zu episode(s) from %zu file(s) -> %s (%.0f kB)\n", data.episodes(),
              files.size(), out.c_str(), static_cast<double>(page.size()) / 1.0e3);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Write one self-contained HTML page (no network: script, style and data inline) that\n"
      "plays the episodes of trajectory files top-down: lanes, the ego, traffic, the action\n"
      "attack's obstacles and crashes, with play/pause, single steps, a time slider and, beside\n"
      "the road, speed, action and reward, and in agent recordings (fullcycle-eval --record,\n"
      "fullcycle-train --record-every) the Q-values, the action on the clean observation and\n"
      "the observation perturbation. Open it in a browser; #episode=E&frame=F in the URL picks\n"
      "episode E of the list (0-based) at frame F. Exit status: 0 written, 2 bad input.",
      "fullcycle-view"};
  std::vector<std::string> inputs;
  std::string out;
  std::string title;
  app.add_option("files", inputs,
                 "Trajectory files (JSON lines); a directory stands for its *.jsonl files in name "
                 "order (e.g. the DIR of fullcycle-eval --record DIR)")
      ->required();
  app.add_option("-o,--out", out, "The HTML file to write, e.g. episode.html")->required();
  app.add_option("--title", title, "The page's title (default: the file name or the file count)");
  if (const auto code = fullcycle::apps::ParseFlags(app, argc, argv, "fullcycle-view")) {
    return *code;
  }
  try {
    return Run(inputs, out, title);
  } catch (const lib::TrajectoryFileError& error) {
    std::fprintf(stderr, "fullcycle-view: %s\n", error.what());
    return fullcycle::apps::kExitBadInput;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "fullcycle-view: internal error: %s\n", error.what());
    return kExitFailure;
  }
}
