// OpenBLAS kernel selection by CPU features, and single-threaded LibTorch.
#include "lib/compute_setup.h"

#include <unistd.h>

#include <cstdlib>
#include <string_view>

#include "agents/single_thread.h"

namespace fullcycle::lib {
namespace {

constexpr const char* kReexecMarker = "FULLCYCLE_KERNEL_SELECTED";

}  // namespace

const char* SelectedOpenBlasCore() {
  __builtin_cpu_init();
  const bool skylakex = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                        __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
                        __builtin_cpu_supports("avx512cd");
  return skylakex ? "SkylakeX" : "";
}

void ConfigureCompute(int argc, char** argv) {
  (void)argc;
  const char* opt_out = std::getenv("FULLCYCLE_NO_KERNEL_SELECT");
  const bool allowed = opt_out == nullptr || std::string_view(opt_out) != "1";
  const char* core = SelectedOpenBlasCore();
  if (allowed && std::getenv("OPENBLAS_CORETYPE") == nullptr && *core != '\0' &&
      std::getenv(kReexecMarker) == nullptr) {
    setenv("OPENBLAS_CORETYPE", core, 1);
    setenv(kReexecMarker, core, 1);
    execv("/proc/self/exe", argv);  // returns only on failure: go on with the default kernels
    unsetenv("OPENBLAS_CORETYPE");
  }
  agents::UseSingleThread();
}

}  // namespace fullcycle::lib
