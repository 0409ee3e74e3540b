#pragma once
// Progress on stderr for long-running commands: a bar with rate and ETA when stderr is
// a TTY, a plain line every `interval_seconds` otherwise; or, with a sink, every count
// handed to the caller instead (a GUI, the Python bindings' callback). Thread-safe `advance`.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>

namespace tg {

/// Receives (label, items done, total) on every advance and once more at the end, from
/// whichever thread advanced, one call at a time and with `done` never decreasing. It
/// must not throw (a caller's error is kept and reported after the call that reports).
using ProgressSink = std::function<void(const std::string& label, std::uint64_t done, std::uint64_t total)>;

struct ProgressOptions {
  bool enabled = true;            ///< false: report nothing (tests, --quiet)
  double interval_seconds = 5.0;  ///< period of plain lines when stderr is not a TTY
  ProgressSink sink{};            ///< set: every count goes here instead of stderr
};

class Progress {
 public:
  Progress(std::string label, std::uint64_t total, ProgressOptions options = {});
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Count `n` more items done; prints when due.
  void advance(std::uint64_t n = 1);
  /// Final line (also called by the destructor).
  void finish();

 private:
  void print(bool final_line);

  std::string label_;
  std::uint64_t total_;
  ProgressOptions options_;
  bool tty_;
  std::atomic<std::uint64_t> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_, last_print_;
  bool finished_ = false;
};

}  // namespace tg
