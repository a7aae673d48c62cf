#pragma once
// The kd-tree's memory format: 8-byte nodes, depth-first, the "below" child stored right
// after its parent. This header is the one definition of the format shared by the software
// traversal and the hardware simulator's traversal unit (tni-simulator.md §1.3).

#include <cstdint>
#include <cstring>

namespace lvbrt {

/// Word 0: split position (inner) or offset into the leaf triangle-index array (leaf).
/// Word 1: bits 0-1 = axis 0/1/2 or 3 for a leaf; bits 2-31 = index of the "above" child
/// (inner) or the number of triangles (leaf; 0 marks an empty leaf).
struct KdNode {
  static constexpr std::uint32_t kLeafTag = 3;
  static constexpr std::uint32_t kMaxIndex = (1u << 30) - 1;

  std::uint32_t word0 = 0;
  std::uint32_t word1 = kLeafTag;

  static KdNode inner(int axis, float split, std::uint32_t above_child) {
    KdNode n;
    std::memcpy(&n.word0, &split, sizeof split);
    n.word1 = static_cast<std::uint32_t>(axis) | (above_child << 2);
    return n;
  }
  static KdNode leaf(std::uint32_t first_triangle, std::uint32_t triangle_count) {
    KdNode n;
    n.word0 = first_triangle;
    n.word1 = kLeafTag | (triangle_count << 2);
    return n;
  }

  bool is_leaf() const { return (word1 & 3u) == kLeafTag; }
  int axis() const { return static_cast<int>(word1 & 3u); }
  float split() const {
    float s;
    std::memcpy(&s, &word0, sizeof s);
    return s;
  }
  /// Inner nodes: the below child is this node's index + 1, the above child is stored.
  std::uint32_t above_child() const { return word1 >> 2; }
  std::uint32_t first_triangle() const { return word0; }
  std::uint32_t triangle_count() const { return word1 >> 2; }
};
static_assert(sizeof(KdNode) == 8, "the node format is 8 bytes");

}  // namespace lvbrt
