#include "core/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "core/format.hpp"

namespace cf {

ProgressMode progress_mode(bool lines_requested) {
  if (isatty(STDERR_FILENO)) return ProgressMode::kBar;
  return lines_requested ? ProgressMode::kLines : ProgressMode::kOff;
}

Progress::Progress(std::string label, std::size_t total, ProgressMode mode)
    : label_(std::move(label)), total_(total), mode_(mode), start_(std::chrono::steady_clock::now()), last_(start_) {}

Progress::~Progress() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (mode_ == ProgressMode::kOff) return;
  if (changed_) draw(true);  // the final state, unless it is already on screen
  if (mode_ == ProgressMode::kBar && drawn_) std::cerr << "\n";
}

void Progress::skip(std::size_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  skipped_ += n;
  changed_ = true;
}

void Progress::status(const std::string& note) {
  std::lock_guard<std::mutex> lock(mutex_);
  note_ = note;
  changed_ = true;
  if (mode_ != ProgressMode::kOff) draw(mode_ == ProgressMode::kBar);
}

void Progress::tick(const std::string& note) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  if (!note.empty()) note_ = note;
  changed_ = true;
  if (mode_ != ProgressMode::kOff) draw(false);
}

void Progress::draw(bool force) {
  const auto now = std::chrono::steady_clock::now();
  const double since_last = std::chrono::duration<double>(now - last_).count();
  // A bar redraws at most 10 times a second; lines every 5 s.
  if (!force && since_last < (mode_ == ProgressMode::kBar ? 0.1 : 5.0) && done_ + skipped_ < total_) return;
  last_ = now;
  changed_ = false;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const std::size_t finished = done_ + skipped_;
  const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0.0;
  std::string line = label_ + ": " + std::to_string(finished) + "/" + std::to_string(total_);
  if (skipped_ > 0) line += " (" + std::to_string(skipped_) + " resumed)";
  line += ", " + num(rate, 3) + "/s, elapsed " + num(elapsed, 3) + " s";
  if (rate > 0 && finished < total_) line += ", ETA " + num(static_cast<double>(total_ - finished) / rate, 3) + " s";
  if (!note_.empty()) line += ", " + note_;
  if (mode_ == ProgressMode::kBar) {
    constexpr int kWidth = 24;
    // Clamped: a job may finish more items than it announced (a budget).
    const int fill = total_ > 0 ? std::min(kWidth, static_cast<int>(kWidth * static_cast<double>(finished) /
                                                                     static_cast<double>(total_)))
                                : kWidth;
    std::cerr << "\r[" << std::string(static_cast<std::size_t>(fill), '#')
              << std::string(static_cast<std::size_t>(kWidth - fill), '.') << "] " << line << "\033[K" << std::flush;
  } else {
    std::cerr << line << "\n" << std::flush;
  }
  drawn_ = true;
}

}  // namespace cf
