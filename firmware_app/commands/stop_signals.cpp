#include "firmware_app/commands/stop_signals.hpp"

#include <csignal>
#include <unistd.h>

namespace deckloc::app {
namespace {

std::atomic<bool> g_stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the flag is set from a signal handler");

void on_stop_signal(int signo) {
  if (g_stop_requested.exchange(true)) _exit(128 + signo);  // second signal: the user insists
  constexpr char kMsg[] = "\ndeckloc: stopping, flushing outputs (signal again to abort)\n";
  const ssize_t ignored = write(STDERR_FILENO, kMsg, sizeof(kMsg) - 1);
  (void)ignored;
}

}  // namespace

const std::atomic<bool>& install_stop_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return g_stop_requested;
}

}  // namespace deckloc::app
