#include "progress.h"

#include <unistd.h>
#include <algorithm>
#include <cstdio>

#include "stop_request.h"

namespace chopper {

Progress::Progress(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}

Progress::~Progress() {
  // Abandoned mid-stage (an error): end the bar's line so the error message stands alone.
  if (!stage_.empty() && !quiet_ && tty_) std::fputc('\n', stderr);
}

void Progress::stage(const std::string& name) {
  throw_if_stopped(stage_.empty() ? name : stage_);
  finish();
  std::lock_guard<std::mutex> lock(mutex_);
  stage_ = name;
  note_.clear();
  start_ = std::chrono::steady_clock::now();
  last_draw_ = {};
  if (!quiet_ && tty_) draw(0);
}

void Progress::update(double fraction) {
  throw_if_stopped(stage_);
  if (quiet_ || !tty_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  draw(fraction);
}

void Progress::note(const std::string& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  note_ = text;
}

void Progress::draw(double fraction) {
  const int width = 30;
  const int filled = int(std::clamp(fraction, 0.0, 1.0) * width);
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  // ETA once the stage is far enough along for the rate to mean something.
  char eta[32] = "";
  if (fraction > 0.05 && fraction < 1)
    std::snprintf(eta, sizeof eta, ", ~%.0f s left", secs * (1 - fraction) / fraction);
  std::fprintf(stderr, "\r%-18s [%s%s] %3d%%  %.1f s%s%s%s   ", stage_.c_str(),
               std::string(size_t(filled), '#').c_str(),
               std::string(size_t(width - filled), '.').c_str(), int(fraction * 100 + 0.5), secs,
               eta, note_.empty() ? "" : "  ", note_.c_str());
  std::fflush(stderr);
}

void Progress::warn(const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  warnings_.push_back(message);
  if (quiet_) return;
  std::fprintf(stderr, "%swarning: %s\n", tty_ && !stage_.empty() ? "\n" : "", message.c_str());
  if (tty_ && !stage_.empty()) draw(0);
}

std::vector<std::string> Progress::warnings() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return warnings_;
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stage_.empty()) return;
  if (!quiet_ && tty_) {
    draw(1.0);
    std::fprintf(stderr, "\n");
  }
  stage_.clear();
}

}  // namespace chopper
