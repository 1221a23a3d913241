// Progress of long jobs (studies, tuning, DP) on stderr: a one-line bar
// (done/total, rate, ETA) redrawn in place on a terminal, or plain periodic
// lines when asked for and stderr is not a terminal, or nothing (the
// default off a terminal). Thread-safe; output goes to stderr only, so
// results never depend on it.
#pragma once

#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace cf {

enum class ProgressMode { kOff, kBar, kLines };

// kBar when stderr is a terminal; else kLines if `lines_requested`, else kOff.
ProgressMode progress_mode(bool lines_requested);

class Progress {
 public:
  Progress(std::string label, std::size_t total, ProgressMode mode);
  ~Progress();  // ends a bar with a newline
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // One more item finished (of `total`); `note` is shown after the counts.
  void tick(const std::string& note = "");
  // Items already done before this run (resumed work): counted, not timed.
  void skip(std::size_t n);
  // What is running now (shown after the counts until the next note); for
  // jobs whose items are few and long, so the line says what it waits on.
  void status(const std::string& note);

 private:
  void draw(bool force);
  std::string label_;
  std::size_t total_;
  ProgressMode mode_;
  std::size_t done_ = 0, skipped_ = 0;
  std::string note_;
  std::chrono::steady_clock::time_point start_, last_;
  std::mutex mutex_;
  bool drawn_ = false;
  bool changed_ = false;  // something happened since the last draw
};

}  // namespace cf
