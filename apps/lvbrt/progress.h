#pragma once
// Progress of long work on stderr. On a terminal: one bar, redrawn when the percentage
// changes and erased at the end. Otherwise (logs, pipes): a line at most every
// kLogInterval seconds, the first after that long, so short runs print nothing. Both show
// the estimated time left (from the rate since the first update). Nothing with --quiet.
// Every subcommand with long work uses this.

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace lvbrt::cli {

class Progress {
 public:
  /// Seconds between lines without a terminal ($LVBRT_PROGRESS_INTERVAL overrides it, for
  /// tests and for logs that want more or fewer lines).
  static constexpr double kLogInterval = 5.0;

  /// `label` starts each line, e.g. "render kdtree".
  explicit Progress(std::string label);
  ~Progress();  // erases the bar
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// `done` of `total` units (done is capped at total, which may be an estimate); callable
  /// from any thread.
  void update(std::uint64_t done, std::uint64_t total);
  /// update() as a callback, for the library's progress hooks (valid while this lives).
  auto callback() {
    return [this](std::uint64_t done, std::uint64_t total) { update(done, total); };
  }

  /// Erases the bar and stops: call before printing a report (the destructor calls it).
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  bool terminal_ = false;
  bool enabled_ = false;
  double interval_ = kLogInterval;
  Clock::time_point last_line_;  // the last line printed (or the start)
  bool rate_started_ = false;
  Clock::time_point rate_start_;  // the first update, and the units done then
  std::uint64_t rate_done_ = 0;
  int last_percent_ = -1;
  bool drawn_ = false;
  std::mutex mutex_;
};

}  // namespace lvbrt::cli
