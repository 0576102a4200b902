/// @file stop_request.h
/// @brief A clean stop on SIGINT/SIGTERM: the handler only sets a flag; every progress point
/// (Progress::stage and update) throws Stopped once it is set, so the run unwinds, the staging
/// folder is removed and nothing is left behind. A second signal kills at once.
#pragma once

#include <stdexcept>

namespace chopper {

class Stopped : public std::runtime_error {
 public:
  explicit Stopped(int signal);
  int signal() const { return signal_; }

 private:
  int signal_;
};

/// Installs the SIGINT and SIGTERM handlers (main does, once).
void install_stop_handlers();

/// @throws Stopped if a stop signal has arrived.
void throw_if_stopped();

}  // namespace chopper
