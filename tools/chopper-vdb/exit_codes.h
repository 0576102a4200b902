/// @file exit_codes.h
/// @brief The exit codes (0 ok, 2 bad usage or bad input, 3 time limit without a result, 1
/// anything else, 128 + signal when stopped) and the one place errors become them.
#pragma once

#include <boost/program_options/errors.hpp>
#include <iostream>
#include <string>

#include "src/errors.h"
#include "src/stop_request.h"

constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2, kExitTimeLimit = 3;

/// Runs @p body, turning an error into its one line on stderr ("chopper-vdb: …"), kept in
/// @p message when given, and its exit code.
template <class F>
int run_guarded(F body, std::string* message = nullptr) {
  std::string line;
  int code = kExitOk;
  try {
    return body();
  } catch (const boost::program_options::error& e) {
    line = std::string(e.what()) + " (see --help)";
    code = kExitBadInput;
  } catch (const chopper::InputError& e) {
    line = e.what();
    code = kExitBadInput;
  } catch (const chopper::TimeLimitReached& e) {
    line = e.what();
    code = kExitTimeLimit;
  } catch (const chopper::Stopped& e) {
    line = e.what();
    code = 128 + e.signal();
  } catch (const std::exception& e) {
    line = std::string("error: ") + e.what();
    code = kExitFailure;
  }
  std::cerr << "chopper-vdb: " << line << '\n';
  if (message) *message = line;
  return code;
}
