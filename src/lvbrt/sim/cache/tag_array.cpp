#include "lvbrt/sim/cache/tag_array.h"

#include <cassert>

namespace lvbrt::sim {

TagArray::TagArray(std::uint32_t sets, std::uint32_t ways)
    : sets_(sets), ways_(ways), set_mask_(sets - 1), tags_(std::size_t{sets} * ways, kInvalid), stamp_(tags_.size(), 0) {
  assert(sets >= 1 && (sets & (sets - 1)) == 0 && ways >= 1);
}

bool TagArray::contains(std::uint64_t line) const {
  const std::size_t base = set_base(line);
  for (std::size_t w = base; w < base + ways_; ++w)
    if (tags_[w] == line) return true;
  return false;
}

std::optional<std::uint64_t> TagArray::fill(std::uint64_t line) {
  const std::size_t base = set_base(line);
  std::size_t victim = base;
  for (std::size_t w = base; w < base + ways_; ++w) {
    if (tags_[w] == line) {
      stamp_[w] = ++clock_;
      return std::nullopt;
    }
    // Invalid ways have stamp 0, so they are taken before any used way.
    if (stamp_[w] < stamp_[victim]) victim = w;
  }
  const std::uint64_t old = tags_[victim];
  tags_[victim] = line;
  stamp_[victim] = ++clock_;
  if (old == kInvalid) return std::nullopt;
  return old;
}

}  // namespace lvbrt::sim
