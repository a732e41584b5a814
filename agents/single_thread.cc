// Pins LibTorch's intra-op thread pool and OpenBLAS to one thread.
#include "agents/single_thread.h"

#include <ATen/Parallel.h>
#include <dlfcn.h>

namespace fullcycle::agents {

bool UseSingleThread() {
  at::set_num_threads(1);
  using SetThreads = void (*)(int);
  void* symbol = dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
  if (symbol == nullptr) return false;
  reinterpret_cast<SetThreads>(symbol)(1);
  return true;
}

}  // namespace fullcycle::agents
