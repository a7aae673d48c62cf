#pragma once
// The scene as the simulated hardware reads it (tni-simulator.md §1.3): where each kd-tree node,
// primitive-list entry, triangle record and LVB header lives in the simulated address space.
// The units' memory accesses are these addresses of the nodes, lists and triangles their
// actual traversal touches.
//
// Layout (docs/sim.md "Scene image"): four regions, each starting on a 4 KiB boundary, in
// this order: nodes (8 bytes each, the tree's own array: depth first, the below child right
// after its parent, the above child's index in the node), primitive lists (4-byte triangle
// indices, the tree's index array), triangle records (48-byte Wald projection records, or
// 64-byte padded ones, in triangle order) and, with LVB headers, one header of
// ceil(lights / 32) 4-byte words per leaf. The functional triangle test is the watertight one
// of the software renderer on the same triangle; the record is its memory footprint.

#include <cstdint>
#include <vector>

#include "lvbrt/accel/kdtree.h"

namespace lvbrt::sim {

class SceneImage {
 public:
  /// `lvb_header_words`: 4-byte words of LVB bits per leaf header (0: no headers).
  SceneImage(const KdTree& tree, std::uint32_t triangle_bytes, std::uint32_t lvb_header_words);

  std::uint64_t node_address(std::uint32_t node) const { return nodes_base_ + 8 * std::uint64_t{node}; }
  /// The address of entry `k` of the tree's triangle index array (a leaf's list is the run
  /// starting at its node's first_triangle()).
  std::uint64_t list_address(std::uint64_t k) const { return lists_base_ + 4 * k; }
  std::uint64_t triangle_address(std::uint32_t tri) const { return triangles_base_ + triangle_bytes_ * std::uint64_t{tri}; }
  std::uint32_t triangle_bytes() const { return triangle_bytes_; }
  std::uint64_t lvb_header_address(std::uint32_t leaf) const {
    return lvb_base_ + 4 * std::uint64_t{lvb_header_words_} * leaf;
  }
  /// Total bytes of the image.
  std::uint64_t bytes() const { return end_; }
  std::uint64_t nodes_base() const { return nodes_base_; }
  std::uint64_t lists_base() const { return lists_base_; }
  std::uint64_t triangles_base() const { return triangles_base_; }
  std::uint64_t lvb_base() const { return lvb_base_; }

  /// Depth of each node (root 0) and its parent (the root's is itself): what a restart's
  /// re-descent from an ancestor walks.
  std::uint32_t depth(std::uint32_t node) const { return depth_[node]; }
  std::uint32_t parent(std::uint32_t node) const { return parent_[node]; }

 private:
  std::uint64_t nodes_base_ = 0, lists_base_ = 0, triangles_base_ = 0, lvb_base_ = 0, end_ = 0;
  std::uint32_t triangle_bytes_ = 48, lvb_header_words_ = 0;
  std::vector<std::uint32_t> depth_, parent_;
};

}  // namespace lvbrt::sim
