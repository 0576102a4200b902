#include "stop_request.h"

#include <atomic>
#include <csignal>
#include <cstdio>

namespace chopper {
namespace {

using Clock = std::chrono::steady_clock;

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");

// The deadline is set once before the run's threads start, then only read.
Clock::time_point g_deadline = Clock::time_point::max();
double g_limit_s = 0;
std::atomic<bool> g_enforced{false};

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

void set_deadline(double limit_s) {
  g_limit_s = limit_s;
  g_deadline = Clock::now() +
               std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limit_s));
  g_enforced = true;
}

void suspend_deadline() {
  g_enforced = false;
}

bool past_deadline() {
  return Clock::now() > g_deadline;
}

void throw_if_stopped(const std::string& stage) {
  if (const int sig = g_signal.load(std::memory_order_relaxed)) throw Stopped(sig);
  if (g_enforced.load(std::memory_order_relaxed) && past_deadline()) {
    char text[160];
    std::snprintf(text, sizeof text, "time limit of %g s reached in stage '%s'; nothing written",
                  g_limit_s, stage.c_str());
    throw TimeLimitReached(text);
  }
}

}  // namespace chopper
