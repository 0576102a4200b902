/// @file progress.h
/// @brief A one-line progress bar on stderr ("stage [####....]  42%  3.1 s, ~4 s left"), silent
/// when quiet or when stderr is not a terminal (logs and pipes get no bar noise). Every call to
/// stage() or update() is also where a stop signal takes effect (stop_request.h).
#pragma once

#include <chrono>
#include <mutex>
#include <string>
#include <vector>

namespace chopper {

class Progress {
 public:
  explicit Progress(bool quiet);
  /// Start a stage; finishes the previous one.
  void stage(const std::string& name);
  /// Fraction of the current stage done (0..1); thread-safe, rate-limited.
  void update(double fraction);
  /// A few words shown after the bar until the stage ends ("parts 12 of ~40"); thread-safe.
  void note(const std::string& text);
  /// A warning line (unless quiet), printed on its own line even mid-bar; kept, quiet or not,
  /// for the report.
  void warn(const std::string& message);
  /// Every warning so far, in order.
  std::vector<std::string> warnings() const;
  /// Finish the current stage (prints its time).
  void finish();
  ~Progress();

 private:
  void draw(double fraction);
  bool quiet_;
  bool tty_;
  std::string stage_;
  std::string note_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::vector<std::string> warnings_;
  mutable std::mutex mutex_;
};

}  // namespace chopper
