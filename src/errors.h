/// @file errors.h
/// @brief The two kinds of failure the core reports: bad input (the user's file or options,
/// exit code 2) and everything else (exit code 1, a plain std::exception).
#pragma once

#include <stdexcept>
#include <string>

namespace chopper {

/// The input (a file, an option value) is unusable. The message names the file or option and
/// the problem in one line.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace chopper
