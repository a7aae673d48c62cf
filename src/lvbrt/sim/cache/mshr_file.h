#pragma once
// Miss status holding registers: entries tagged by line, each parking a bounded number of
// waiters. The L2 uses it as its MSHR file; the L1 uses it as the ray accumulation buffer,
// whose rows are exactly such entries (tni-simulator.md §3). Entries are found by line
// through a small chained hash index, so a lookup costs the same for 16 RAB rows and 64 L2
// MSHRs, and a release only unlinks its entry (an open-addressing index had to shift the rest
// of the probe run back, the costliest part of every fill). At least eight buckets per entry:
// a miss's find walks its bucket's whole chain and a release walks it up to its entry, and
// with two per entry the L2's file, full most of the time, still had chains to walk on most
// finds and releases. The waiter type is the user's: L1 indices for the L2 (MshrFile), runs
// of tokens with their park cycles for the RAB.

#include <cassert>
#include <cstdint>
#include <span>
#include <vector>

namespace lvbrt::sim {

template <class Waiter>
class BasicMshrFile {
 public:
  BasicMshrFile(std::uint32_t entries, std::uint32_t waiters_per_entry)
      : per_(waiters_per_entry), entries_(entries), waiters_(std::size_t{entries} * waiters_per_entry), free_(entries) {
    for (std::uint32_t i = entries; i-- > 0;) free_[free_count_++] = static_cast<int>(i);
    std::uint32_t index_bits = 1;
    while ((std::size_t{1} << index_bits) < 8 * std::size_t{entries}) ++index_bits;
    hash_shift_ = 64 - index_bits;
    buckets_.assign(std::size_t{1} << index_bits, -1);
  }

  /// Entry holding `line`, or -1.
  int find(std::uint64_t line) const {
    int e = buckets_[bucket(line)];
    while (e >= 0 && entries_[static_cast<std::size_t>(e)].line != line) e = entries_[static_cast<std::size_t>(e)].next;
    return e;
  }
  /// A fresh entry for `line` with `waiter` parked in it (a miss allocates its entry for its
  /// own requester), or -1 when all are in use.
  int allocate(std::uint64_t line, const Waiter& waiter) {
    if (free_count_ == 0) return -1;
    const int e = free_[--free_count_];
    assert(line != kFree && find(line) < 0);
    int& head = buckets_[bucket(line)];
    entries_[static_cast<std::size_t>(e)] = {line, 0, 1, head};
    head = e;
    waiters_[static_cast<std::size_t>(e) * per_] = waiter;
    return e;
  }
  /// Parks a waiter; false when the entry already holds waiters_per_entry.
  bool add_waiter(int e, const Waiter& waiter) {
    Entry& en = entries_[static_cast<std::size_t>(e)];
    const std::uint32_t end = en.head + en.count;
    if (end >= per_) return false;
    waiters_[static_cast<std::size_t>(e) * per_ + end] = waiter;
    ++en.count;
    return true;
  }
  /// The waiter parked last, to update in place (the RAB extends its newest run). Precondition:
  /// waiting(e) > 0.
  Waiter& newest_waiter(int e) {
    Entry& en = entries_[static_cast<std::size_t>(e)];
    assert(en.count > 0);
    return waiters_[static_cast<std::size_t>(e) * per_ + en.head + en.count - 1];
  }
  std::uint32_t waiting(int e) const { return entries_[static_cast<std::size_t>(e)].count; }
  /// Removes and returns the oldest waiter. Precondition: waiting(e) > 0.
  Waiter pop_waiter(int e) {
    Entry& en = entries_[static_cast<std::size_t>(e)];
    assert(en.count > 0);
    --en.count;
    return waiters_[static_cast<std::size_t>(e) * per_ + en.head++];
  }
  /// The waiters of entry e, oldest first, left parked (for a release that follows: it
  /// writes nothing a new allocation does not reset).
  std::span<const Waiter> waiters(int e) const {
    const Entry& en = entries_[static_cast<std::size_t>(e)];
    return {&waiters_[static_cast<std::size_t>(e) * per_ + en.head], en.count};
  }
  /// Removes every waiter of entry e and returns them, oldest first; the span stays valid
  /// until the entry gets a waiter again.
  std::span<const Waiter> take_waiters(int e) {
    const std::span<const Waiter> out = waiters(e);
    Entry& en = entries_[static_cast<std::size_t>(e)];
    en.head += en.count;
    en.count = 0;
    return out;
  }
  std::uint64_t line(int e) const { return entries_[static_cast<std::size_t>(e)].line; }
  void release(int e) {
    Entry& en = entries_[static_cast<std::size_t>(e)];
    assert(en.line != kFree);
    int* link = &buckets_[bucket(en.line)];
    while (*link != e) link = &entries_[static_cast<std::size_t>(*link)].next;
    *link = en.next;
    en.line = kFree;
    free_[free_count_++] = e;
  }

  bool full() const { return free_count_ == 0; }
  std::size_t in_use() const { return entries_.size() - free_count_; }
  std::size_t entries() const { return entries_.size(); }

 private:
  static constexpr std::uint64_t kFree = ~std::uint64_t{0};

  // Multiplicative hashing: strided lines (a power-of-two stride) spread over the buckets.
  std::size_t bucket(std::uint64_t line) const {
    return static_cast<std::size_t>((line * 0x9e3779b97f4a7c15ull) >> hash_shift_);
  }

  struct Entry {
    std::uint64_t line = kFree;     // kFree when the entry is not in use
    std::uint32_t head = 0, count = 0;  // the waiters are waiters_[e * per_ + head ...][count]
    int next = -1;                  // the next entry in this entry's bucket, -1 at the end
  };
  std::uint32_t per_;
  std::vector<Entry> entries_;
  std::vector<Waiter> waiters_;
  // The free entries as a stack, free_[0 .. free_count_), sized once: push and pop without
  // push_back's capacity check.
  std::vector<int> free_;
  std::uint32_t free_count_ = 0;
  std::uint32_t hash_shift_;  // 64 - log2(bucket count): the hash's top bits pick the bucket
  std::vector<int> buckets_;  // first entry per bucket, -1 when empty
};

/// The L2's MSHRs: the waiters are L1 indices.
using MshrFile = BasicMshrFile<std::uint32_t>;

}  // namespace lvbrt::sim
