// Stack-based kd-tree traversal of one ray, front to back (closest hit) or until the first hit
// (any hit). The batch queries trace coherent groups as packets (kdtree_packet.cpp) with the
// same per-ray results.

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/accel/kdtree_packet.h"
#include "lvbrt/accel/kdtree_traverse_common.h"

namespace lvbrt {
namespace kd_detail {
namespace {

struct StackEntry {
  std::uint32_t node;
  float t0, t1;
};

// Walks the tree in front-to-back order and calls `visit_leaf(node)` for every non-empty leaf
// whose interval is reached; the visitor returns false to stop. `far_bound` gives the current
// upper end of the search interval (the closest hit so far). Empty leaves are skipped: visiting
// one changes nothing.
template <class LeafVisitor, class FarBound>
void traverse(const KdTree& tree, const Ray& ray, LeafVisitor&& visit_leaf, FarBound&& far_bound) {
  const Vec3f inv_dir = inverse_direction(ray);
  float t0, t1;
  if (!root_interval(tree, ray, inv_dir, t0, t1)) return;
  const KdNode* nodes = tree.nodes().data();
  // Plain arrays: the split axis indexes them without branching.
  const float org[3] = {ray.org.x, ray.org.y, ray.org.z};
  const float inv[3] = {inv_dir.x, inv_dir.y, inv_dir.z};
  const float dir[3] = {ray.dir.x, ray.dir.y, ray.dir.z};
  StackEntry stack[kStackSize];
  int sp = 0;
  std::uint32_t node = 0;
  while (true) {
    if (far_bound() < t0) {  // the rest of the ray lies beyond the closest hit
      if (sp == 0) return;
      --sp;
      node = stack[sp].node;
      t0 = stack[sp].t0;
      t1 = stack[sp].t1;
      continue;
    }
    const KdNode& n = nodes[node];
    if (!n.is_leaf()) {
      const int axis = n.axis();
      const float split = n.split();
      const float o = org[axis];
      const bool below_first = o < split || (o == split && dir[axis] <= 0.0f);
      const std::uint32_t first = below_first ? node + 1 : n.above_child();
      const std::uint32_t second = below_first ? n.above_child() : node + 1;
      if (dir[axis] == 0.0f) {  // parallel to the plane: one side, or both if in it
        if (o == split) stack[sp++] = {second, t0, t1};
        node = first;
        continue;
      }
      const float t_split = (split - o) * inv[axis];
      // Rounding in t_split, t0 and t1 must never send a ray that crosses the plane at its hit
      // point to one side only: the two triangles sharing an edge in the plane may sit in
      // different leaves. The comparisons allow for that error and visit both sides near it.
      const float tol = kTimeTolerance * (std::abs(t_split) + std::max(std::abs(split), std::abs(o)) * std::abs(inv[axis]));
      // The sign of t_split is exact (float subtraction keeps the sign), so a plane at or behind
      // the origin, which `first` already faces away from, needs no allowance.
      if (t_split <= 0.0f || t_split - tol > t1) {
        node = first;
      } else if (t_split + tol < t0) {
        node = second;
      } else {
        stack[sp++] = {second, std::max(t0, t_split - tol), t1};
        node = first;
        t1 = std::min(t1, t_split + tol);
      }
      continue;
    }
    if (n.triangle_count() != 0 && !visit_leaf(node)) return;
    if (sp == 0) return;
    --sp;
    node = stack[sp].node;
    t0 = stack[sp].t0;
    t1 = stack[sp].t1;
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

bool occluded_single(const KdTree& tree, const Ray& ray) {
  bool blocked = false;
  const WatertightRay wray(ray);
  traverse(
      tree, ray,
      [&](std::uint32_t node) {
        blocked = any_hit_in_leaf(tree, ray, wray, node);
        return !blocked;
      },
      [&] { return ray.tmax; });
  return blocked;
}

}  // namespace kd_detail

RayHit KdTree::intersect(const Ray& ray) const { return kd_detail::intersect_single(*this, ray); }

bool KdTree::occluded(const Ray& ray) const { return kd_detail::occluded_single(*this, ray); }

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

}  // namespace lvbrt
