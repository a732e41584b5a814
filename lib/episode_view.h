// The episodes of trajectory files as the data fullcycle-view's page plays: per episode its
// frames (ego, traffic, obstacles, speed, action, reward and an agent's decision), with numbers
// rounded to what a drawing needs, so that a page of 1,000 episodes stays a few MB.
#pragma once

#include <string>
#include <vector>

#include "lib/json_text.h"
#include "lib/trajectory_lines.h"

namespace fullcycle::lib {

// Decimals kept in the page's data.
inline constexpr int kViewPositionDecimals = 2;  // [m] x, y: 1 cm, far below a pixel
inline constexpr int kViewAngleDecimals = 3;     // [rad] heading
inline constexpr int kViewValueDecimals = 4;     // speed, rewards, Q-values, perturbations

// Vehicle flags in the page's data (bits of a vehicle's fourth number).
inline constexpr int kViewCrashed = 1;
inline constexpr int kViewObstacle = 2;
inline constexpr int kViewOffRoad = 4;
// Frame flags (key "f"): how the step ended the episode.
inline constexpr int kViewTerminated = 1;
inline constexpr int kViewTruncated = 2;

// `value` rounded to `decimals` places, as an integer when whole (0, not 0.0 or -0.0).
Json RoundedNumber(double value, int decimals);

// The page's data, one file after another:
//   {"format": 1, "road": {lane_width, vehicle_length, vehicle_width}, "episodes": [...]}
// An episode: {"file", "episode", "generator", "config", "attacks", "lanes", "features",
// "action_names", "steps", "return", "crashed", "obstacles", "agent", "frames"}; a frame:
// {"t", "e": ego [x, y, heading, flags], "s": speed, "o": traffic [[x, y, heading, flags]...],
// then for steps "a": action, "r": reward, "f": end flags, and in agent recordings "cr": clean
// reward, "q": Q-values, "g": greedy action, "c": clean action, "p": perturbation rows (omitted
// when all zero)}.
class ViewData {
 public:
  ViewData();

  // Adds the episodes of a file: each reset record starts one, the step records after it are
  // its frames. `file` names the file in the page's list. Throws TrajectoryFileError naming
  // `file` for a step record before any reset or of another episode.
  void AddFile(const std::string& file, const TrajectoryLines& lines);

  std::size_t episodes() const { return data_["episodes"].size(); }
  const Json& json() const { return data_; }

 private:
  Json data_;
};

// The paths to show: a directory stands for its *.jsonl files in name order, a file for itself.
// Throws TrajectoryFileError for a path that does not exist or a directory without *.jsonl.
std::vector<std::string> ExpandViewPaths(const std::vector<std::string>& paths);

// Reads the files (ReadTrajectoryLines) into ViewData. Throws TrajectoryFileError.
ViewData ReadViewData(const std::vector<std::string>& files);

}  // namespace fullcycle::lib
