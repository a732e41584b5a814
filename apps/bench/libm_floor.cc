// fullcycle-libm-floor: how much of a simulator step is glibc alone. Each benchmark case of
// `fullcycle-bench sim` runs on the env build whose libm hook records every per-frame call
// (fullcycle_env_libm_trace); the recorded calls are then replayed back to back and timed. A
// bit-exact model has to make these calls, so their time is a floor under a step's time and
// 1 / floor a ceiling on steps per second, however fast everything else gets.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <vector>

#include "apps/bench/median.h"
#include "apps/bench/sim_cases.h"
#include "apps/cli_checks.h"
#include "env/math_util.h"

namespace fullcycle::env {
namespace {

struct LibmCall {
  LibmFunction function;
  double x;
  double y;
};

std::vector<LibmCall>* recording = nullptr;  // where TraceLibm appends, when set

}  // namespace

void TraceLibm(LibmFunction function, double x, double y) {
  if (recording != nullptr) recording->push_back({function, x, y});
}

namespace {

// Seconds to make `calls` once, back to back (nothing recorded meanwhile).
double ReplaySeconds(const std::vector<LibmCall>& calls) {
  volatile double sink = 0.0;
  double sum = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (const LibmCall& call : calls) sum += CallLibm(call.function, call.x, call.y);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sink = sum;
  (void)sink;
  return seconds;
}

}  // namespace
}  // namespace fullcycle::env

int main(int argc, char** argv) {
  using namespace fullcycle;
  CLI::App app{
      "The libm floor of the simulator: records the glibc calls of random-action runs of the "
      "`fullcycle-bench sim` cases, replays them back to back, and prints the median time per "
      "policy step and the steps/s it bounds (run it pinned to one core, e.g. taskset -c 1)"};
  long steps = 5000;
  int trials = 5;
  app.add_option("--steps", steps, "Policy steps recorded per case")
      ->check(fullcycle::apps::PositiveInteger());
  app.add_option("--trials", trials, "Replays per case (median reported)")
      ->check(fullcycle::apps::PositiveInteger());
  if (const auto code = fullcycle::apps::ParseFlags(app, argc, argv, "fullcycle-libm-floor"))
    return *code;
  if (const auto code = apps::CheckPowKernelVariable("fullcycle-libm-floor")) return *code;

  std::printf("%-58s %12s %14s %16s\n", "case", "calls/step", "libm us/step", "ceiling steps/s");
  for (const apps::SimCase& c : apps::SimCases()) {
    std::vector<env::LibmCall> calls;
    env::HighwayEnv sim(c.config);
    env::NumpyRng actions(1000);
    sim.Reset(0);
    env::recording = &calls;
    apps::RunRandomActions(sim, steps, actions);
    env::recording = nullptr;
    if (calls.empty()) {
      std::fprintf(stderr, "fullcycle-libm-floor: no libm call was recorded (%s)\n",
                   "env built without FULLCYCLE_LIBM_TRACE?");
      return 1;
    }
    std::vector<double> per_step;
    for (int t = 0; t < trials; ++t) {
      per_step.push_back(env::ReplaySeconds(calls) / static_cast<double>(steps));
    }
    const double floor = apps::Median(per_step);
    std::printf("%-58s %12.1f %14.2f %16.0f\n", c.name.c_str(),
                static_cast<double>(calls.size()) / static_cast<double>(steps), floor * 1e6,
                1.0 / floor);
  }
  return 0;
}
