#pragma once
// Build-internal (kdtree_build.cpp): a subtree written directly in the tree's final
// depth-first format. Sequential parts of the build append to the piece they are given;
// a subtree built in parallel gets its own piece, appended (relocated) when both children
// are done. This replaces a pointer tree that was flattened at the end: no allocation per
// node or leaf, no second pass over scattered nodes.

#include <cstdint>
#include <vector>

#include "lvbrt/accel/kdtree.h"

namespace lvbrt::kdbuild {

/// Node indices (above children, KdLeaf::node) and triangle offsets (KdNode::first_triangle,
/// KdLeaf::first) are relative to the start of the piece.
struct Subtree {
  std::vector<KdNode> nodes;
  std::vector<KdLeaf> leaves;
  std::vector<std::uint32_t> indices;

  /// Appends `other` after this piece's nodes, leaves and indices, shifting its references.
  void append(const Subtree& other) {
    const auto node_offset = static_cast<std::uint32_t>(nodes.size());
    const auto index_offset = static_cast<std::uint32_t>(indices.size());
    nodes.reserve(nodes.size() + other.nodes.size());
    for (const KdNode& n : other.nodes) {
      if (n.is_leaf()) {
        nodes.push_back(KdNode::leaf(n.first_triangle() + index_offset, n.triangle_count()));
      } else {
        nodes.push_back(KdNode::inner(n.axis(), n.split(), n.above_child() + node_offset));
      }
    }
    leaves.reserve(leaves.size() + other.leaves.size());
    for (KdLeaf leaf : other.leaves) {
      leaf.node += node_offset;
      leaf.first += index_offset;
      leaves.push_back(leaf);
    }
    indices.insert(indices.end(), other.indices.begin(), other.indices.end());
  }
};

}  // namespace lvbrt::kdbuild
