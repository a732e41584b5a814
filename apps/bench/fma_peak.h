// The FP32 fused multiply-add peak of one core, measured: a loop of independent FMAs whose
// accumulators stay in registers (AVX-512 where the CPU has it, else AVX2).
#pragma once

namespace fullcycle::apps {

struct FmaPeak {
  double gflops = 0.0;   // FP32 GFLOP/s (an FMA counts 2 per lane), best of several runs
  const char* isa = "";  // "avx512" or "avx2" ("none" without either: gflops 0)
};

// with_avx512 false: the AVX2 loop even where the CPU has AVX-512 (the peak of the learner's
// AVX2 path, half the AVX-512 one).
FmaPeak MeasureFmaPeak(bool with_avx512);

}  // namespace fullcycle::apps
