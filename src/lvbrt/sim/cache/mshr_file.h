#pragma once
// Miss status holding registers: entries tagged by line, each parking a bounded number of
// waiters. The L2 uses it as its MSHR file; the L1 uses it as the ray accumulation buffer,
// whose rows are exactly such entries (tni-simulator.md §3).

#include <cassert>
#include <cstdint>
#include <vector>

namespace lvbrt::sim {

class MshrFile {
 public:
  MshrFile(std::uint32_t entries, std::uint32_t waiters_per_entry)
      : per_(waiters_per_entry), lines_(entries, kFree), head_(entries, 0), count_(entries, 0),
        waiters_(std::size_t{entries} * waiters_per_entry, 0) {
    for (std::uint32_t i = entries; i-- > 0;) free_.push_back(static_cast<int>(i));
  }

  /// Entry holding `line`, or -1. Free entries hold kFree, so the scan is one compare per
  /// entry over one array (lines are byte addresses / line size, never kFree).
  int find(std::uint64_t line) const {
    const std::uint64_t* lines = lines_.data();
    for (std::size_t e = 0, n = lines_.size(); e < n; ++e)
      if (lines[e] == line) return static_cast<int>(e);
    return -1;
  }
  /// A fresh entry for `line`, or -1 when all are in use.
  int allocate(std::uint64_t line) {
    if (free_.empty()) return -1;
    const int e = free_.back();
    free_.pop_back();
    const auto i = static_cast<std::size_t>(e);
    assert(line != kFree);
    lines_[i] = line, head_[i] = 0, count_[i] = 0;
    return e;
  }
  /// Parks a waiter; false when the entry already holds waiters_per_entry.
  bool add_waiter(int e, std::uint32_t waiter) {
    const auto i = static_cast<std::size_t>(e);
    if (head_[i] + count_[i] >= per_) return false;
    waiters_[i * per_ + head_[i] + count_[i]] = waiter;
    ++count_[i];
    return true;
  }
  bool entry_full(int e) const { return head_[static_cast<std::size_t>(e)] + count_[static_cast<std::size_t>(e)] >= per_; }
  std::uint32_t waiting(int e) const { return count_[static_cast<std::size_t>(e)]; }
  /// Removes and returns the oldest waiter. Precondition: waiting(e) > 0.
  std::uint32_t pop_waiter(int e) {
    const auto i = static_cast<std::size_t>(e);
    assert(count_[i] > 0);
    --count_[i];
    return waiters_[i * per_ + head_[i]++];
  }
  std::uint64_t line(int e) const { return lines_[static_cast<std::size_t>(e)]; }
  void release(int e) {
    assert(lines_[static_cast<std::size_t>(e)] != kFree);
    lines_[static_cast<std::size_t>(e)] = kFree;
    free_.push_back(e);
  }

  bool full() const { return free_.empty(); }
  std::size_t in_use() const { return lines_.size() - free_.size(); }
  std::size_t entries() const { return lines_.size(); }
  std::uint32_t waiters_per_entry() const { return per_; }

 private:
  static constexpr std::uint64_t kFree = ~std::uint64_t{0};
  std::uint32_t per_;
  std::vector<std::uint64_t> lines_;  // kFree when the entry is not in use
  std::vector<std::uint32_t> head_, count_;
  std::vector<std::uint32_t> waiters_;
  std::vector<int> free_;
};

}  // namespace lvbrt::sim
