// The failure path of FULLCYCLE_DCHECK: a swappable handler, by default print and abort.
#include "env/dcheck.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>

namespace fullcycle::env {
namespace {

void PrintAndAbort(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: FULLCYCLE_DCHECK failed: %s\n", file, line, condition);
  std::abort();
}

std::atomic<DcheckHandler> handler{PrintAndAbort};

}  // namespace

DcheckHandler SetDcheckHandler(DcheckHandler new_handler) {
  return handler.exchange(new_handler != nullptr ? new_handler : PrintAndAbort);
}

void DcheckFailed(const char* condition, const char* file, int line) {
  handler.load()(condition, file, line);
}

}  // namespace fullcycle::env
