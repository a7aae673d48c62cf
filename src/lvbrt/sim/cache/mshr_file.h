#pragma once
// Miss status holding registers: entries tagged by line, each parking a bounded number of
// waiters. The L2 uses it as its MSHR file; the L1 uses it as the ray accumulation buffer,
// whose rows are exactly such entries (tni-simulator.md §3). Entries are found by line
// through a small open-addressing index (linear probing, backward-shift deletion), so a
// lookup costs the same for 16 RAB rows and 64 L2 MSHRs.

#include <cassert>
#include <cstdint>
#include <span>
#include <vector>

namespace lvbrt::sim {

class MshrFile {
 public:
  MshrFile(std::uint32_t entries, std::uint32_t waiters_per_entry)
      : per_(waiters_per_entry), lines_(entries, kFree), head_(entries, 0), count_(entries, 0),
        waiters_(std::size_t{entries} * waiters_per_entry, 0) {
    for (std::uint32_t i = entries; i-- > 0;) free_.push_back(static_cast<int>(i));
    while ((std::size_t{1} << index_bits_) < 2 * std::size_t{entries}) ++index_bits_;  // load <= 1/2
    index_.assign(std::size_t{1} << index_bits_, -1);
  }

  /// Entry holding `line`, or -1.
  int find(std::uint64_t line) const {
    const std::size_t mask = index_.size() - 1;
    for (std::size_t i = home(line);; i = (i + 1) & mask) {
      const int e = index_[i];
      if (e < 0) return -1;
      if (lines_[static_cast<std::size_t>(e)] == line) return e;
    }
  }
  /// A fresh entry for `line`, or -1 when all are in use.
  int allocate(std::uint64_t line) {
    if (free_.empty()) return -1;
    const int e = free_.back();
    free_.pop_back();
    const auto i = static_cast<std::size_t>(e);
    assert(line != kFree && find(line) < 0);
    lines_[i] = line, head_[i] = 0, count_[i] = 0;
    const std::size_t mask = index_.size() - 1;
    std::size_t slot = home(line);
    while (index_[slot] >= 0) slot = (slot + 1) & mask;
    index_[slot] = e;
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
  /// Removes every waiter of entry e and returns them, oldest first; the span stays valid
  /// until the entry gets a waiter again.
  std::span<const std::uint32_t> take_waiters(int e) {
    const auto i = static_cast<std::size_t>(e);
    const std::span<const std::uint32_t> out(&waiters_[i * per_ + head_[i]], count_[i]);
    head_[i] += count_[i];
    count_[i] = 0;
    return out;
  }
  std::uint64_t line(int e) const { return lines_[static_cast<std::size_t>(e)]; }
  void release(int e) {
    assert(lines_[static_cast<std::size_t>(e)] != kFree);
    unindex(e);
    lines_[static_cast<std::size_t>(e)] = kFree;
    free_.push_back(e);
  }

  bool full() const { return free_.empty(); }
  std::size_t in_use() const { return lines_.size() - free_.size(); }
  std::size_t entries() const { return lines_.size(); }
  std::uint32_t waiters_per_entry() const { return per_; }

 private:
  static constexpr std::uint64_t kFree = ~std::uint64_t{0};

  std::size_t home(std::uint64_t line) const {
    return static_cast<std::size_t>((line * 0x9e3779b97f4a7c15ull) >> (64 - index_bits_));
  }
  // Removes entry e from the index and shifts later members of its probe run back, so every
  // run stays unbroken (no tombstones).
  void unindex(int e) {
    const std::size_t mask = index_.size() - 1;
    std::size_t hole = home(lines_[static_cast<std::size_t>(e)]);
    while (index_[hole] != e) hole = (hole + 1) & mask;
    for (std::size_t j = (hole + 1) & mask; index_[j] >= 0; j = (j + 1) & mask) {
      const std::size_t want = home(lines_[static_cast<std::size_t>(index_[j])]);
      // index_[j] may move into the hole unless its home lies cyclically in (hole, j].
      const bool stays = hole < j ? (want > hole && want <= j) : (want > hole || want <= j);
      if (stays) continue;
      index_[hole] = index_[j];
      hole = j;
    }
    index_[hole] = -1;
  }

  std::uint32_t per_;
  std::vector<std::uint64_t> lines_;  // kFree when the entry is not in use
  std::vector<std::uint32_t> head_, count_;
  std::vector<std::uint32_t> waiters_;
  std::vector<int> free_;
  std::uint32_t index_bits_ = 1;
  std::vector<int> index_;  // entry per slot, -1 when empty
};

}  // namespace lvbrt::sim
