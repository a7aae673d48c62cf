#include "progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "cli_common.h"
#include "lvbrt/base/parse_number.h"

namespace lvbrt::cli {
namespace {

// "1 h 02 min", "3 min 05 s", "42 s".
std::string duration_text(double seconds) {
  const auto s = static_cast<long long>(seconds + 0.5);
  char buf[48];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%lld h %02lld min", s / 3600, s / 60 % 60);
  else if (s >= 60)
    std::snprintf(buf, sizeof buf, "%lld min %02lld s", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%lld s", s);
  return buf;
}

}  // namespace

Progress::Progress(std::string label)
    : label_(std::move(label)), terminal_(::isatty(STDERR_FILENO) == 1), enabled_(!quiet()),
      last_line_(Clock::now()) {
  if (const char* env = std::getenv("LVBRT_PROGRESS_INTERVAL")) {
    double v = 0;
    if (parse_double(env, v) == NumberStatus::kOk && v >= 0) interval_ = v;
  }
}

Progress::~Progress() { finish(); }

void Progress::finish() {
  const std::lock_guard lock(mutex_);
  if (terminal_ && drawn_) std::fprintf(stderr, "\r\033[K");
  drawn_ = false;
  enabled_ = false;
}

void Progress::update(std::uint64_t done, std::uint64_t total) {
  if (!enabled_ || total == 0) return;
  done = std::min(done, total);  // a total that is an estimate (lvbrt sim's rays) may be passed
  const int percent = static_cast<int>(100 * done / total);
  const Clock::time_point now = Clock::now();
  const std::lock_guard lock(mutex_);
  // The rate is measured from the first update, so that setup before the work (a kd-tree
  // build) does not inflate the estimate.
  if (!rate_started_) {
    rate_started_ = true;
    rate_start_ = now;
    rate_done_ = done;
  }
  const double elapsed = std::chrono::duration<double>(now - rate_start_).count();
  const std::string eta = done > rate_done_ && done < total && elapsed > 0
                              ? ", " + duration_text(elapsed * double(total - done) / double(done - rate_done_)) + " left"
                              : "";
  if (terminal_) {
    if (percent == last_percent_) return;
    last_percent_ = percent;
    drawn_ = true;
    constexpr int kWidth = 40;
    const int fill = percent * kWidth / 100;
    std::fprintf(stderr, "\r\033[K%s [%s%s] %3d%%%s", label_.c_str(), std::string(fill, '#').c_str(),
                 std::string(kWidth - fill, '.').c_str(), percent, eta.c_str());
  } else {
    if (std::chrono::duration<double>(now - last_line_).count() < interval_ || done >= total) return;
    last_line_ = now;
    std::fprintf(stderr, "%s: %d%% (%llu of %llu)%s\n", label_.c_str(), percent, static_cast<unsigned long long>(done),
                 static_cast<unsigned long long>(total), eta.c_str());
  }
  std::fflush(stderr);
}

}  // namespace lvbrt::cli
