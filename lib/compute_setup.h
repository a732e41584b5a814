// Process-level compute settings for the LibTorch apps: one thread per run, and OpenBLAS
// kernels that match the CPU.
#pragma once

namespace fullcycle::lib {

// Debian's OpenBLAS 0.3.21 does not recognise recent AVX-512 CPUs and falls back to SSE-only
// kernels. If OPENBLAS_CORETYPE is unset and the CPU has AVX-512 F/BW/DQ/VL/CD (what OpenBLAS's
// SkylakeX kernels use), this sets OPENBLAS_CORETYPE=SkylakeX and re-executes the program once,
// because OpenBLAS reads the variable when it loads. A user's own OPENBLAS_CORETYPE is never
// changed; FULLCYCLE_NO_KERNEL_SELECT=1 turns the selection off. Then it pins LibTorch and
// OpenBLAS to one thread. Call first thing in main() (after checking the variables that can
// make the run bad input, e.g. apps::CheckPowKernelVariable).
void ConfigureCompute(int argc, char** argv);

// The OPENBLAS_CORETYPE the selection would choose on this CPU ("" for none).
const char* SelectedOpenBlasCore();

}  // namespace fullcycle::lib
