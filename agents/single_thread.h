// Pins LibTorch's intra-op thread pool and OpenBLAS to one thread (the benchmarks' and tests'
// setting: one run per core).
#pragma once

namespace fullcycle::agents {

// torch::set_num_threads(1), and openblas_set_num_threads(1) when the process has OpenBLAS
// loaded (found with dlsym, so there is no link dependency). Returns whether OpenBLAS was found.
bool UseSingleThread();

}  // namespace fullcycle::agents
