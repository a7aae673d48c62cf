#pragma once
// Set-associative tag store with true LRU replacement (tni-simulator.md §3). Lines are
// identified by their line number (byte address / line size); set = line mod sets.

#include <cstdint>
#include <optional>
#include <vector>

namespace lvbrt::sim {

class TagArray {
 public:
  /// sets must be a power of two, ways >= 1.
  TagArray(std::uint32_t sets, std::uint32_t ways);

  /// Looks a line up; a hit makes it the most recently used.
  bool access(std::uint64_t line) {
    const std::size_t base = set_base(line);
    for (std::size_t w = base; w < base + ways_; ++w)
      if (ways_of_sets_[w].tag == line) {
        ways_of_sets_[w].stamp = ++clock_;
        return true;
      }
    return false;
  }
  /// Looks a line up without touching the LRU order.
  bool contains(std::uint64_t line) const;
  /// Installs a line as most recently used (replacing the least recently used way, invalid
  /// ways first); returns the evicted line, if a valid one was replaced. A line already
  /// present is only made most recently used.
  std::optional<std::uint64_t> fill(std::uint64_t line);

  std::uint32_t sets() const { return sets_; }
  std::uint32_t ways() const { return ways_; }

 private:
  static constexpr std::uint64_t kInvalid = ~std::uint64_t{0};
  std::size_t set_base(std::uint64_t line) const { return static_cast<std::size_t>(line & set_mask_) * ways_; }

  std::uint32_t sets_, ways_;
  std::uint64_t set_mask_;
  struct Way {
    std::uint64_t tag = kInvalid;
    std::uint64_t stamp = 0;  // last use; the smallest in a set is the LRU way
  };
  std::vector<Way> ways_of_sets_;  // set-major; tag and stamp side by side: one host cache line per set
  std::uint64_t clock_ = 0;
};

}  // namespace lvbrt::sim
