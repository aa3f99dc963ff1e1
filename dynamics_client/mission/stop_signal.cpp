#include "dynamics_client/mission/stop_signal.h"

#include <unistd.h>

#include <csignal>
#include <cstring>

namespace bathyray {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<const char*> g_message{""};

extern "C" void OnStopSignal(int) {
  if (g_stop.exchange(true)) _exit(130);  // the second Ctrl-C
  const char* message = g_message.load();
  (void)!write(STDERR_FILENO, message, std::strlen(message));
}

}  // namespace

const std::atomic<bool>* InstallStopSignal(const char* message) {
  g_message.store(message);
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  return &g_stop;
}

}  // namespace bathyray
