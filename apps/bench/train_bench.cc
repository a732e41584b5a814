// `fullcycle-bench train`: ms per update of the fused Learner against TextbookLearner on the
// authors' networks (obs 20, Linear 1024 layers, batch 20), one thread, with the fraction of the
// core's measured FMA peak; the greedy action and the FGSM perturbation of one observation.
#include "apps/bench/train_bench.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "agents/agent_config.h"
#include "agents/learner.h"
#include "agents/single_thread.h"
#include "agents/small_gemm.h"
#include "agents/tensor_batch.h"
#include "agents/textbook_update.h"
#include "apps/bench/fma_peak.h"
#include "apps/bench/host.h"
#include "apps/bench/median.h"
#include "apps/bench/timing.h"
#include "apps/cli_checks.h"
#include "attacks/observation_attack.h"
#include "env/numpy_rng.h"

namespace fullcycle::apps {
namespace {

constexpr std::int64_t kObsSize = 20;     // the authors' input_net (5 rows x 4 features)
constexpr std::int64_t kNumActions = 5;   // output_net
constexpr double kTargetPeakShare = 0.6;  // an update at >= 60% of the FMA peak
constexpr std::uint64_t kSeed = 7;
constexpr int kActsPerTrial = 200;  // greedy actions and FGSM perturbations timed per trial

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

struct CaseResult {
  Medians textbook;
  Medians ours;
  Medians act;
  Medians fgsm;
  double update_flops = 0.0;
};

// Floating-point operations of one update (2 per multiply-add of the products): the target
// network's forward on s', the online forward on s (and s' for the double target), the input
// gradient of every layer but the first and every weight gradient, on batch_size rows.
double UpdateFlops(const agents::Learner& learner) {
  const auto batch = static_cast<double>(learner.config().batch_size);
  const bool double_target = agents::UsesDoubleTarget(learner.config().algorithm);
  const agents::QNetworkImpl& net = learner.online();
  double forward = 0.0;
  double backward = 0.0;
  auto add_stack = [&](const agents::LinearStackImpl& stack, bool fed_by_observation) {
    const auto& layers = stack.layers();
    for (std::size_t i = 0; i < layers.size(); ++i) {
      const auto macs = static_cast<double>(layers[i]->weight.numel());
      forward += macs;
      backward += (i == 0 && fed_by_observation ? 1.0 : 2.0) * macs;
    }
  };
  const bool has_trunk = !net.trunk().is_empty();
  if (has_trunk) add_stack(*net.trunk(), true);
  for (const auto& stream : net.streams()) add_stack(*stream, !has_trunk);
  return 2.0 * batch * (forward * (double_target ? 3.0 : 2.0) + backward);
}

CaseResult RunCase(const TrainCase& c, int updates, int trials) {
  agents::Learner learner(c.config, kObsSize, kNumActions, kSeed);
  env::NumpyRng data_rng(kSeed);
  FillReplayRandomly(learner, data_rng);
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
  std::vector<Timing> fgsm_ms;
  env::EnvSpec spec;
  spec.obs_rows = 5;
  spec.obs_features = 4;
  spec.num_actions = static_cast<int>(kNumActions);
  attacks::ObservationAttack fgsm(attacks::ObservationAttackConfig{}, spec, kSeed);
  std::vector<float> attacked(obs);
  for (int t = 0; t < trials; ++t) {
    textbook_ms.push_back(MsPerCall(updates, textbook_update));
    ours_ms.push_back(MsPerCall(updates, ours_update));
    act_ms.push_back(MsPerCall(kActsPerTrial, [&] { learner.GreedyAction(obs.data()); }));
    fgsm_ms.push_back(MsPerCall(kActsPerTrial, [&] {
      attacked = obs;
      fgsm.Perturb(learner, attacked);
    }));
  }
  return {MediansOf(textbook_ms), MediansOf(ours_ms), MediansOf(act_ms), MediansOf(fgsm_ms),
          UpdateFlops(learner)};
}

void PrintHeader(int updates, int trials, const FmaPeak& peak) {
  const bool openblas = agents::UseSingleThread();
  const char* blas_core = std::getenv("OPENBLAS_CORETYPE");
  std::printf("CPU: %s\n", CpuDescription().c_str());
  std::printf(
      "train bench: obs %ld, actions %ld, batch 20, one thread; ours: small-batch kernels %s; "
      "textbook: LibTorch autograd + Adam on OpenBLAS (pinned: %s; OPENBLAS_CORETYPE=%s); "
      "%d updates x %d trials, medians\n",
      static_cast<long>(kObsSize), static_cast<long>(kNumActions),
      agents::GemmPathName(agents::ActiveGemmPath()), openblas ? "yes" : "not found",
      blas_core != nullptr ? blas_core : "unset (auto-detected)", updates, trials);
  std::printf("FP32 FMA peak of one core (register-resident %s loop): %.1f GFLOP/s\n", peak.isa,
              peak.gflops);
  std::printf(
      "ms per call, wall clock (thread CPU time in brackets: robust to a busy machine); "
      "GFLOP/s and share of peak from the CPU time\n");
  std::printf("%-12s %20s %20s %14s %8s %6s %18s %18s %s\n", "algorithm", "textbook ms", "ours ms",
              "speed-up", "GFLOP/s", "peak", "greedy act ms", "FGSM ms", ">= 60% of peak");
}

void RunAll(int updates, int trials) {
  // The peak of the instructions the products use: AVX2's on the AVX2 path.
  const FmaPeak peak = MeasureFmaPeak(agents::ActiveGemmPath() != agents::GemmPath::kAvx2);
  PrintHeader(updates, trials, peak);
  for (const TrainCase& c : Cases()) {
    const CaseResult r = RunCase(c, updates, trials);
    const double gflops = r.update_flops / (r.ours.cpu_ms * 1e6);
    const double share = peak.gflops > 0.0 ? gflops / peak.gflops : 0.0;
    std::printf(
        "%-12s %9.3f [%8.3f] %9.3f [%8.3f] %5.1fx [%5.1fx] %8.1f %5.0f%% %7.3f [%8.3f] %7.3f "
        "[%8.3f] %s\n",
        c.name.c_str(), r.textbook.wall_ms, r.textbook.cpu_ms, r.ours.wall_ms, r.ours.cpu_ms,
        r.textbook.wall_ms / r.ours.wall_ms, r.textbook.cpu_ms / r.ours.cpu_ms, gflops,
        100.0 * share, r.act.wall_ms, r.act.cpu_ms, r.fgsm.wall_ms, r.fgsm.cpu_ms,
        share >= kTargetPeakShare ? "met" : "missed");
    std::fflush(stdout);
  }
}

}  // namespace

void AddTrainBenchCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "train",
      "Milliseconds per learner update: the fused update against the textbook LibTorch "
      "update of the same math, for dqn, double_dqn and dueling_dqn (authors' networks), with "
      "the share of the core's measured FMA peak; the greedy action and the FGSM perturbation "
      "of one observation");
  static int updates = 200;
  static int trials = 5;
  cmd->add_option("--updates", updates, "Updates per trial and implementation")
      ->check(PositiveInteger());
  cmd->add_option("--trials", trials, "Trials (median reported)")->check(PositiveInteger());
  cmd->callback([] { RunAll(updates, trials); });
}

}  // namespace fullcycle::apps
