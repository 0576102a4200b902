/// @file stop_request.h
/// @brief A clean stop on SIGINT/SIGTERM or at a deadline (--time-limit): the handler only sets
/// a flag; every progress point (Progress::stage and update) throws Stopped or TimeLimitReached,
/// so the run unwinds, the staging folder is removed and nothing is left behind. A second signal
/// kills at once.
#pragma once

#include <chrono>
#include <stdexcept>
#include <string>

namespace chopper {

class Stopped : public std::runtime_error {
 public:
  explicit Stopped(int signal);
  int signal() const { return signal_; }

 private:
  int signal_;
};

class TimeLimitReached : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Installs the SIGINT and SIGTERM handlers (main does, once).
void install_stop_handlers();

/// From now on progress points throw TimeLimitReached once @p limit_s seconds have passed.
void set_deadline(double limit_s);
/// Progress points stop checking the deadline (a stage that must finish once reached).
void suspend_deadline();
/// True once a deadline set by set_deadline has passed (suspended or not); never throws.
bool past_deadline();

/// @throws Stopped if a stop signal has arrived, TimeLimitReached (naming @p stage) if the
/// deadline is enforced and has passed.
void throw_if_stopped(const std::string& stage);

}  // namespace chopper
