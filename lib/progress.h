// Progress of a long run on stderr: one updating line on a terminal, plain lines otherwise.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

namespace fullcycle::lib {

class ProgressLine {
 public:
  // `quiet` silences it; plain lines are printed at most every `plain_interval_s` seconds.
  explicit ProgressLine(bool quiet, double plain_interval_s = 10.0);

  // Reports `done` of `total` units; rate and ETA are computed here. `status` is called only
  // when a line is actually printed (the call sits in the training loop).
  void Update(std::int64_t done, std::int64_t total, const std::function<std::string()>& status);
  // Units done before this start (a resumed run): the rate counts only what follows.
  void SetStartingPoint(std::int64_t done) { base_done_ = done; }
  // Ends the line (a final newline on a terminal).
  void Finish();

 private:
  bool quiet_;
  bool tty_;
  double plain_interval_s_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  bool printed_ = false;
  std::int64_t base_done_ = 0;
};

// "1h02m", "3m05s", "42s".
std::string FormatDuration(double seconds);

}  // namespace fullcycle::lib
