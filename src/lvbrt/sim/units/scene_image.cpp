#include "lvbrt/sim/units/scene_image.h"

#include <utility>

namespace lvbrt::sim {
namespace {

constexpr std::uint64_t kRegionAlign = 4096;
std::uint64_t align_up(std::uint64_t x) { return (x + kRegionAlign - 1) / kRegionAlign * kRegionAlign; }

}  // namespace

SceneImage::SceneImage(const KdTree& tree, std::uint32_t triangle_bytes, std::uint32_t lvb_header_words)
    : triangle_bytes_(triangle_bytes), lvb_header_words_(lvb_header_words) {
  const std::uint64_t nodes = tree.nodes().size(), indices = tree.triangle_indices().size();
  nodes_base_ = 0;
  lists_base_ = align_up(nodes_base_ + 8 * nodes);
  triangles_base_ = align_up(lists_base_ + 4 * indices);
  lvb_base_ = align_up(triangles_base_ + std::uint64_t{triangle_bytes} * tree.triangles().size());
  end_ = lvb_base_ + 4 * std::uint64_t{lvb_header_words} * tree.leaves().size();
  // Depth and parent of every node, with an explicit stack (depth first, as laid out).
  depth_.assign(nodes, 0);
  parent_.assign(nodes, 0);
  if (nodes == 0) return;
  std::vector<std::uint32_t> todo{0};
  while (!todo.empty()) {
    const std::uint32_t n = todo.back();
    todo.pop_back();
    const KdNode& node = tree.nodes()[n];
    if (node.is_leaf()) continue;
    for (const std::uint32_t child : {n + 1, node.above_child()}) {
      depth_[child] = depth_[n] + 1;
      parent_[child] = n;
      todo.push_back(child);
    }
  }
}

}  // namespace lvbrt::sim
