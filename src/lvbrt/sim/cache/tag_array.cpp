#include "lvbrt/sim/cache/tag_array.h"

#include <cassert>

namespace lvbrt::sim {

TagArray::TagArray(std::uint32_t sets, std::uint32_t ways)
    : sets_(sets), ways_(ways), set_mask_(sets - 1), ways_of_sets_(std::size_t{sets} * ways) {
  assert(sets >= 1 && (sets & (sets - 1)) == 0 && ways >= 1);
}

bool TagArray::contains(std::uint64_t line) const {
  const std::size_t base = set_base(line);
  for (std::size_t w = base; w < base + ways_; ++w)
    if (ways_of_sets_[w].tag == line) return true;
  return false;
}

std::optional<std::uint64_t> TagArray::fill(std::uint64_t line) {
  const std::size_t base = set_base(line);
  std::size_t victim = base;
  for (std::size_t w = base; w < base + ways_; ++w) {
    if (ways_of_sets_[w].tag == line) {
      ways_of_sets_[w].stamp = ++clock_;
      return std::nullopt;
    }
    // Invalid ways have stamp 0, so they are taken before any used way.
    if (ways_of_sets_[w].stamp < ways_of_sets_[victim].stamp) victim = w;
  }
  const std::uint64_t old = ways_of_sets_[victim].tag;
  ways_of_sets_[victim] = {line, ++clock_};
  if (old == kInvalid) return std::nullopt;
  return old;
}

}  // namespace lvbrt::sim
