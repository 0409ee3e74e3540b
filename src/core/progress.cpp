#include "tactigrasp/core/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace tg {
namespace {

std::string format_duration(double s) {
  char buf[32];
  if (s < 0 || s > 1e7) return "--:--";
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%02ld:%02ld", t / 60, t % 60);
  return buf;
}

}  // namespace

Progress::Progress(std::string label, std::uint64_t total, ProgressOptions options)
    : label_(std::move(label)),
      total_(total),
      options_(options),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

Progress::~Progress() { finish(); }

void Progress::advance(std::uint64_t n) {
  done_.fetch_add(n, std::memory_order_relaxed);
  if (!options_.enabled) return;
  if (options_.sink) {
    // Read under the lock, so the counts a sink sees never go back.
    std::lock_guard lock(mutex_);
    options_.sink(label_, done_.load(std::memory_order_relaxed), total_);
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  const double period = tty_ ? 0.1 : options_.interval_seconds;
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  if (std::chrono::duration<double>(now - last_print_).count() < period) return;
  last_print_ = now;
  print(false);
}

void Progress::finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (!options_.enabled) return;
  if (options_.sink)
    options_.sink(label_, done_.load(std::memory_order_relaxed), total_);
  else
    print(true);
}

void Progress::print(bool final_line) {
  const std::uint64_t done = done_.load(std::memory_order_relaxed);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double eta = (rate > 0 && total_ > done) ? (total_ - done) / rate : 0.0;
  const double frac = total_ ? static_cast<double>(done) / total_ : 1.0;
  if (tty_) {
    constexpr int width = 30;
    const int filled = static_cast<int>(frac * width);
    std::string bar(filled, '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r%s [%s] %llu/%llu %5.1f%%  %.1f/s  ETA %s  elapsed %s%s",
                 label_.c_str(), bar.c_str(), static_cast<unsigned long long>(done),
                 static_cast<unsigned long long>(total_), 100.0 * frac, rate,
                 format_duration(eta).c_str(), format_duration(elapsed).c_str(),
                 final_line ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s: %llu/%llu (%.1f%%), %.1f/s, ETA %s, elapsed %s\n", label_.c_str(),
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total_),
                 100.0 * frac, rate, format_duration(eta).c_str(),
                 format_duration(elapsed).c_str());
  }
  std::fflush(stderr);
}

}  // namespace tg
