// SIGINT and SIGTERM as a request to stop cleanly: the first signal sets a flag that the
// training loop reads between two episodes (it then writes a checkpoint and exits); a second
// one ends the process at once with status 128 + signal.
#pragma once

namespace fullcycle::lib {

void InstallStopHandlers();

// The signal that asked to stop (SIGINT or SIGTERM), or 0.
int StopRequested();

// Forgets a request (tests).
void ClearStopRequest();

}  // namespace fullcycle::lib
