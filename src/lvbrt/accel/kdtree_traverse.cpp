// Stack-based kd-tree traversal of one ray, front to back (closest hit) or until the first hit
// (any hit). The batch queries trace coherent groups as packets (kdtree_packet.cpp) with the
// same per-ray results.

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/accel/kdtree_packet.h"
#include "lvbrt/accel/kdtree_traverse_common.h"
#include "lvbrt/accel/kdtree_walk.h"

namespace lvbrt {
namespace kd_detail {
namespace {

// Walks the tree in front-to-back order and calls `visit_leaf(node)` for every non-empty leaf
// whose interval is reached; the visitor returns false to stop. `far_bound` gives the current
// upper end of the search interval (the closest hit so far). Empty leaves are skipped: visiting
// one changes nothing. The walk itself is KdWalk's (kdtree_walk.h), which the simulator's
// traversal units take a node at a time.
template <class LeafVisitor, class FarBound>
void traverse(const KdTree& tree, const Ray& ray, LeafVisitor&& visit_leaf, FarBound&& far_bound) {
  KdWalk walk;
  if (!walk.start(tree, ray)) return;
  const KdNode* nodes = tree.nodes().data();
  while (walk.next(far_bound())) {
    const std::uint32_t node = walk.node();
    const KdWalk::Step step = walk.step(nodes[node]);
    if (step == KdWalk::Step::kInner) continue;
    if (step == KdWalk::Step::kLeaf && !visit_leaf(node)) return;
    if (!walk.pop()) return;
  }
}

}  // namespace

RayHit intersect_single(const KdTree& tree, const Ray& ray) {
  ClosestHitState state(ray);
  const WatertightRay wray(ray);
  traverse(
      tree, ray,
      [&](std::uint32_t node) {
        closest_hit_in_leaf(tree, ray, wray, node, state);
        return true;
      },
      [&] { return state.frontier(); });
  if (!state.best.hit()) state.best.t = ray.tmax;
  return state.best;
}

std::uint32_t occluder_single(const KdTree& tree, const Ray& ray) {
  std::uint32_t occluder = kNoHit;
  const WatertightRay wray(ray);
  traverse(
      tree, ray,
      [&](std::uint32_t node) {
        occluder = first_hit_in_leaf(tree, ray, wray, node);
        return occluder == kNoHit;
      },
      [&] { return ray.tmax; });
  return occluder;
}

}  // namespace kd_detail

RayHit KdTree::intersect(const Ray& ray) const { return kd_detail::intersect_single(*this, ray); }

bool KdTree::occluded(const Ray& ray) const { return kd_detail::occluded_single(*this, ray); }

std::uint32_t KdTree::occluder(const Ray& ray) const { return kd_detail::occluder_single(*this, ray); }

void KdTree::intersect(std::span<const Ray> rays, std::span<RayHit> hits) const {
  kd_detail::intersect_batch(*this, rays, hits);
}

void KdTree::occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const {
  kd_detail::occluded_batch(*this, rays, blocked);
}

void KdTree::intersect_serial(std::span<const Ray> rays, std::span<RayHit> hits) const {
  kd_detail::intersect_serial(*this, rays, hits);
}

void KdTree::occluded_serial(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const {
  kd_detail::occluded_serial(*this, rays, blocked);
}

void KdTree::occluders_serial(std::span<const Ray> rays, std::span<std::uint32_t> occluders) const {
  kd_detail::occluders_serial(*this, rays, occluders);
}

}  // namespace lvbrt
