// The stop flag and its signal handlers.
#include "lib/stop_signal.h"

#include <unistd.h>

#include <csignal>

namespace fullcycle::lib {
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void OnStopSignal(int signal) {
  if (g_stop_signal != 0) _exit(128 + signal);
  g_stop_signal = signal;
}

}  // namespace

void InstallStopHandlers() {
  struct sigaction action = {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int StopRequested() { return g_stop_signal; }

void ClearStopRequest() { g_stop_signal = 0; }

}  // namespace fullcycle::lib
