// `fullcycle-bench train`: ms per update of the fused Learner against TextbookLearner on the
// authors' networks (obs 20, Linear 1024 layers, batch 20; issue 3 section Speed), one thread.
#include "apps/bench/train_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "agents/agent_config.h"
#include "agents/learner.h"
#include "agents/single_thread.h"
#include "agents/tensor_batch.h"
#include "agents/textbook_update.h"
#include "apps/bench/host.h"
#include "apps/bench/median.h"
#include "apps/cli_checks.h"
#include "env/numpy_rng.h"

namespace fullcycle::apps {
namespace {

constexpr std::int64_t kObsSize = 20;    // the authors' input_net (5 rows x 4 features)
constexpr std::int64_t kNumActions = 5;  // output_net
constexpr double kTargetMs = 4.0;        // issue 3: at most 4 ms per update
constexpr std::uint64_t kSeed = 7;
constexpr int kGreedyActs = 200;  // greedy actions timed per trial

struct TrainCase {
  std::string name;
  agents::AgentConfig config;
};

// The authors' three agents (reference code section 2).
std::vector<TrainCase> Cases() {
  agents::AgentConfig dqn;  // the defaults are the authors' DQN
  agents::AgentConfig ddqn = dqn;
  ddqn.algorithm = agents::Algorithm::kDoubleDqn;
  ddqn.tau = 0.1;
  agents::AgentConfig dueling = dqn;
  dueling.algorithm = agents::Algorithm::kDuelingDqn;
  dueling.network.dueling_layout = agents::DuelingLayout::kSeparateStreams;
  dueling.network.stream_hidden = {1024};
  return {{"dqn", dqn}, {"double_dqn", ddqn}, {"dueling_dqn", dueling}};
}

// Fills the buffer to warm-up with random transitions.
void FillReplay(agents::Learner& learner, env::NumpyRng& rng) {
  std::vector<float> obs(kObsSize);
  std::vector<float> next_obs(kObsSize);
  for (std::int64_t i = 0; i < learner.config().warmup; ++i) {
    for (auto& x : obs) x = static_cast<float>(rng.Uniform(-1.0, 1.0));
    for (auto& x : next_obs) x = static_cast<float>(rng.Uniform(-1.0, 1.0));
    learner.Observe({obs.data(), rng.Integers(kNumActions), static_cast<float>(rng.NextDouble()),
                     next_obs.data(), rng.NextDouble() < 0.05});
  }
}

double ThreadCpuMs() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) * 1e3 + static_cast<double>(now.tv_nsec) * 1e-6;
}

// Wall-clock and thread-CPU milliseconds per call of `body`.
struct Timing {
  double wall_ms;
  double cpu_ms;
};

template <typename F>
Timing MsPerCall(int calls, F&& body) {
  const double cpu_start = ThreadCpuMs();
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < calls; ++i) body();
  const std::chrono::duration<double, std::milli> elapsed =
      std::chrono::steady_clock::now() - start;
  return {elapsed.count() / calls, (ThreadCpuMs() - cpu_start) / calls};
}

struct Medians {
  double wall_ms;
  double cpu_ms;
};

Medians MediansOf(const std::vector<Timing>& timings) {
  std::vector<double> wall;
  std::vector<double> cpu;
  for (const Timing& t : timings) {
    wall.push_back(t.wall_ms);
    cpu.push_back(t.cpu_ms);
  }
  return {Median(wall), Median(cpu)};
}

struct CaseResult {
  Medians textbook;
  Medians ours;
  Medians act;
};

CaseResult RunCase(const TrainCase& c, int updates, int trials) {
  agents::Learner learner(c.config, kObsSize, kNumActions, kSeed);
  env::NumpyRng data_rng(kSeed);
  FillReplay(learner, data_rng);
  agents::TextbookLearner textbook(c.config, learner.online(), learner.target());
  agents::TensorBatch batch = agents::TensorBatch::Allocate(c.config.batch_size, kObsSize);
  std::vector<float> obs(kObsSize, 0.1f);

  // Both sample from the same buffer; the first update of each (Adam state set-up) is untimed.
  auto textbook_update = [&] {
    learner.replay().Sample(c.config.batch_size, batch.Out());
    textbook.UpdateOn(batch);
  };
  auto ours_update = [&] { learner.Update(); };
  textbook_update();
  ours_update();
  std::vector<Timing> textbook_ms;
  std::vector<Timing> ours_ms;
  std::vector<Timing> act_ms;
  for (int t = 0; t < trials; ++t) {
    textbook_ms.push_back(MsPerCall(updates, textbook_update));
    ours_ms.push_back(MsPerCall(updates, ours_update));
    act_ms.push_back(MsPerCall(kGreedyActs, [&] { learner.GreedyAction(obs.data()); }));
  }
  return {MediansOf(textbook_ms), MediansOf(ours_ms), MediansOf(act_ms)};
}

void RunAll(int updates, int trials) {
  const bool openblas = agents::UseSingleThread();
  const char* blas_core = std::getenv("OPENBLAS_CORETYPE");
  std::printf("CPU: %s\n", CpuDescription().c_str());
  std::printf(
      "train bench: obs %ld, actions %ld, batch 20, one thread (OpenBLAS pinned: %s; "
      "OPENBLAS_CORETYPE=%s); %d updates x %d trials, medians\n",
      static_cast<long>(kObsSize), static_cast<long>(kNumActions), openblas ? "yes" : "not found",
      blas_core != nullptr ? blas_core : "unset (auto-detected)", updates, trials);
  std::printf(
      "ms per update, wall clock (thread CPU time in brackets: robust to a busy machine)\n");
  std::printf("%-12s %20s %20s %14s %18s %s\n", "algorithm", "textbook ms", "ours ms", "ratio",
              "greedy act ms", "ours <= 4 ms");
  for (const TrainCase& c : Cases()) {
    const CaseResult r = RunCase(c, updates, trials);
    std::printf("%-12s %9.3f [%8.3f] %9.3f [%8.3f] %5.1fx [%5.1fx] %7.3f [%8.3f] %s\n",
                c.name.c_str(), r.textbook.wall_ms, r.textbook.cpu_ms, r.ours.wall_ms,
                r.ours.cpu_ms, r.textbook.wall_ms / r.ours.wall_ms,
                r.textbook.cpu_ms / r.ours.cpu_ms, r.act.wall_ms, r.act.cpu_ms,
                r.ours.wall_ms <= kTargetMs ? "met" : "missed");
    std::fflush(stdout);
  }
}

}  // namespace

void AddTrainBenchCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "train",
      "Milliseconds per learner update: the fused update against the textbook LibTorch "
      "update of the same math, for dqn, double_dqn and dueling_dqn (authors' networks)");
  static int updates = 200;
  static int trials = 5;
  cmd->add_option("--updates", updates, "Updates per trial and implementation")
      ->check(PositiveInteger());
  cmd->add_option("--trials", trials, "Trials (median reported)")->check(PositiveInteger());
  cmd->callback([] { RunAll(updates, trials); });
}

}  // namespace fullcycle::apps
