// fullcycle-bench: benchmarks of the simulator (`sim`), the learner (`train`) and whole training
// iterations (`loop`).
#include <CLI/CLI.hpp>

#include "apps/bench/loop_bench.h"
#include "apps/bench/sim_bench.h"
#include "apps/bench/train_bench.h"
#include "apps/cli_checks.h"
#include "lib/compute_setup.h"

int main(int argc, char** argv) {
  if (const auto code = fullcycle::apps::CheckPowKernelVariable("fullcycle-bench")) return *code;
  fullcycle::lib::ConfigureCompute(argc, argv);
  CLI::App app{
      "FullCycle benchmarks. Run one thread per process; compare ratios, not absolute "
      "times, on shared machines."};
  app.require_subcommand(1);
  fullcycle::apps::AddSimBenchCommand(app);
  fullcycle::apps::AddTrainBenchCommand(app);
  fullcycle::apps::AddLoopBenchCommand(app);
  if (const auto code = fullcycle::apps::ParseFlags(app, argc, argv, "fullcycle-bench"))
    return *code;
  return 0;
}
