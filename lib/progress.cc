// Progress line with rate and ETA, throttled to a few redraws per second.
#include "lib/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace fullcycle::lib {
namespace {

constexpr double kTtyInterval = 0.25;  // [s] between redraws on a terminal

}  // namespace

ProgressLine::ProgressLine(bool quiet, double plain_interval_s)
    : quiet_(quiet),
      tty_(isatty(STDERR_FILENO) != 0),
      plain_interval_s_(plain_interval_s),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

std::string FormatDuration(double seconds) {
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  } else if (s >= 60) {
    std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%lds", s);
  }
  return text;
}

void ProgressLine::Update(std::int64_t done, std::int64_t total,
                          const std::function<std::string()>& status) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since_print = std::chrono::duration<double>(now - last_print_).count();
  const bool last = done >= total;
  if (printed_ && !last && since_print < (tty_ ? kTtyInterval : plain_interval_s_)) return;
  last_print_ = now;
  printed_ = true;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done - base_done_) / elapsed : 0.0;
  const std::string eta =
      rate > 0 ? FormatDuration(static_cast<double>(total - done) / rate) : std::string("?");
  const double percent =
      total > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0;
  std::fprintf(stderr, "%s%lld/%lld updates (%.1f%%) | %s | %.0f/s | ETA %s%s",
               tty_ ? "\r\033[K" : "", static_cast<long long>(done), static_cast<long long>(total),
               percent, status().c_str(), rate, eta.c_str(), tty_ ? "" : "\n");
  std::fflush(stderr);
}

void ProgressLine::Finish() {
  if (!quiet_ && tty_ && printed_) std::fputc('\n', stderr);
}

}  // namespace fullcycle::lib
