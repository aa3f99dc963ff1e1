// Ctrl-C (SIGINT) and SIGTERM as a stop request: the first sets the flag and prints
// `message` to stderr, so the command stops cleanly at its next check; the second quits at
// once with status 130.
#pragma once

#include <atomic>

namespace bathyray {

// Installs the handlers (once per process; a later call only replaces the message, which
// must outlive the process, e.g. a string literal). Returns the flag.
const std::atomic<bool>* InstallStopSignal(const char* message);

}  // namespace bathyray
