#include "stop_request.h"

#include <atomic>
#include <csignal>
#include <string>

namespace chopper {
namespace {

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void on_stop_signal(int sig) {
  if (g_signal.exchange(sig) != 0) {
    // The second signal: the user means it.
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

}  // namespace

Stopped::Stopped(int signal)
    : std::runtime_error(std::string("stopped by ") + (signal == SIGINT ? "SIGINT" : "SIGTERM") +
                         "; nothing written"),
      signal_(signal) {}

void install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

void throw_if_stopped() {
  if (const int sig = g_signal.load(std::memory_order_relaxed)) throw Stopped(sig);
}

}  // namespace chopper
