#pragma once
// Light visibility bits: one bit per (leaf, light), packed in 64-bit words, one row per leaf id.
// Bit 0: no other non-empty leaf lies between the light and the leaf, so no primitive of
// another leaf can shadow a point of this leaf from that light. Empty leaves hold no hit
// points; their rows are all ones and never consulted.

#include <cstdint>
#include <vector>

namespace lvbrt {

class LvbTable {
 public:
  LvbTable() = default;
  LvbTable(std::size_t leaves, std::size_t lights)
      : leaves_(leaves), lights_(lights), words_per_leaf_((lights + 63) / 64),
        words_(leaves * words_per_leaf_, ~std::uint64_t{0}) {}

  std::size_t leaf_count() const { return leaves_; }
  std::size_t light_count() const { return lights_; }
  std::size_t words_per_leaf() const { return words_per_leaf_; }

  bool bit(std::size_t leaf, std::size_t light) const {
    return (words_[leaf * words_per_leaf_ + light / 64] >> (light % 64)) & 1u;
  }
  void set(std::size_t leaf, std::size_t light, bool value) {
    std::uint64_t& w = words_[leaf * words_per_leaf_ + light / 64];
    const std::uint64_t mask = std::uint64_t{1} << (light % 64);
    w = value ? (w | mask) : (w & ~mask);
  }
  /// The row of a leaf (what a ray carries after a hit in that leaf).
  const std::uint64_t* row(std::size_t leaf) const { return words_.data() + leaf * words_per_leaf_; }

  const std::vector<std::uint64_t>& words() const { return words_; }
  std::vector<std::uint64_t>& words() { return words_; }
  std::size_t memory_bytes() const { return words_.size() * sizeof(std::uint64_t); }

  friend bool operator==(const LvbTable&, const LvbTable&) = default;

 private:
  std::size_t leaves_ = 0, lights_ = 0, words_per_leaf_ = 0;
  std::vector<std::uint64_t> words_;
};

}  // namespace lvbrt
