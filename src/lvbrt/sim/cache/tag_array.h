#pragma once
// Set-associative tag store with true LRU replacement (tni-simulator.md §3). Lines are
// identified by their line number (byte address / line size); set = line mod sets.

#include <cassert>
#include <cstdint>
#include <vector>

namespace lvbrt::sim {

class TagArray {
 public:
  /// sets must be a power of two, ways >= 1.
  TagArray(std::uint32_t sets, std::uint32_t ways);

  /// Looks a line up; a hit makes it the most recently used.
  bool access(std::uint64_t line) {
    Way* w = set_of(line);
    Way* const end = w + ways_;
    do  // a set has at least one way
      if (w->tag == line) {
        w->stamp = ++clock_;
        return true;
      }
    while (++w != end);
    return false;
  }
  /// Asks the host to bring a line's set into its cache (a hint; changes nothing simulated).
  void prefetch(std::uint64_t line) const { __builtin_prefetch(ways_of_sets_.data() + set_base(line)); }
  /// Looks a line up without touching the LRU order.
  bool contains(std::uint64_t line) const;
  /// Installs a line known to be absent (a cache filling the line it missed, which nothing
  /// else installs meanwhile) as most recently used, in the least recently used way (invalid
  /// ways first: their stamp is 0). Inline: it is on every fill of both levels.
  void install_absent(std::uint64_t line) {
    assert(!contains(line));
    Way* const set = set_of(line);
    Way* victim = set;
    for (Way* w = set + 1; w != set + ways_; ++w)
      if (w->stamp < victim->stamp) victim = w;
    *victim = {line, ++clock_};
  }

  std::uint32_t sets() const { return sets_; }
  std::uint32_t ways() const { return ways_; }

 private:
  static constexpr std::uint64_t kInvalid = ~std::uint64_t{0};
  std::size_t set_base(std::uint64_t line) const { return static_cast<std::size_t>(line & set_mask_) * ways_; }
  struct Way {
    std::uint64_t tag = kInvalid;
    std::uint64_t stamp = 0;  // last use; the smallest in a set is the LRU way
  };
  Way* set_of(std::uint64_t line) { return ways_of_sets_.data() + set_base(line); }

  std::uint32_t sets_, ways_;
  std::uint64_t set_mask_;
  std::vector<Way> ways_of_sets_;  // set-major; tag and stamp side by side: one host cache line per set
  std::uint64_t clock_ = 0;
};

}  // namespace lvbrt::sim
