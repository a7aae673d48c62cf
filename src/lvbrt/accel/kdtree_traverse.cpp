// Stack-based kd-tree traversal, front to back (closest hit) or until the first hit (any hit).

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "lvbrt/accel/kdtree.h"

namespace lvbrt {
namespace {

constexpr int kStackSize = 64;  // depth_limit() caps depth at 60

// Relative error allowed in computed plane-crossing times (about 8 float ulps).
constexpr float kTimeTolerance = 1e-6f;

struct StackEntry {
  std::uint32_t node;
  float t0, t1;
};

// Clips [tmin, tmax] to the box; false when the ray misses it.
bool clip_to_box(const Ray& ray, const Vec3f& inv_dir, const Aabbf& box, float& t0, float& t1) {
  t0 = ray.tmin;
  t1 = ray.tmax;
  for (int k = 0; k < 3; ++k) {
    if (ray.dir[k] == 0.0f) {
      if (ray.org[k] < box.lo[k] || ray.org[k] > box.hi[k]) return false;
      continue;
    }
    float a = (box.lo[k] - ray.org[k]) * inv_dir[k];
    float b = (box.hi[k] - ray.org[k]) * inv_dir[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

// Largest coordinate magnitude (box and origin) over |dir| per axis: the scale of the
// absolute rounding error of slab times.
float box_scale(const Aabbf& box, const Ray& ray, const Vec3f& inv_dir) {
  float s = 0;
  for (int k = 0; k < 3; ++k)
    if (ray.dir[k] != 0.0f)
      s = std::max(s, std::max({std::abs(box.lo[k]), std::abs(box.hi[k]), std::abs(ray.org[k])}) * std::abs(inv_dir[k]));
  return s;
}

bool inside_widened(const Aabbf& box, const Vec3f& p, float tol) {
  for (int k = 0; k < 3; ++k)
    if (!(p[k] >= box.lo[k] - tol && p[k] <= box.hi[k] + tol)) return false;
  return true;
}

}  // namespace

// Walks the tree in front-to-back order and calls `visit_leaf(node, t0, t1)` for every leaf
// whose interval is reached; the visitor returns false to stop. `far_bound` gives the current
// upper end of the search interval (the closest hit so far).
template <class LeafVisitor, class FarBound>
static void traverse(const KdTree& tree, const Ray& ray, LeafVisitor&& visit_leaf, FarBound&& far_bound) {
  const auto& nodes = tree.nodes();
  if (nodes.empty() || tree.bounds().empty()) return;
  const Vec3f inv_dir{1.0f / ray.dir.x, 1.0f / ray.dir.y, 1.0f / ray.dir.z};
  float t0, t1;
  if (!clip_to_box(ray, inv_dir, tree.bounds(), t0, t1)) return;
  {  // the same allowance for the root interval (flat scenes give t0 == t1)
    const float slack = kTimeTolerance * (std::abs(t0) + std::abs(t1) + box_scale(tree.bounds(), ray, inv_dir));
    t0 = std::max(ray.tmin, t0 - slack);
    t1 += slack;
  }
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
    if (!visit_leaf(node, t0, t1)) return;
    if (sp == 0) return;
    --sp;
    node = stack[sp].node;
    t0 = stack[sp].t0;
    t1 = stack[sp].t1;
  }
}

RayHit KdTree::intersect(const Ray& ray) const {
  RayHit best;
  best.t = ray.tmax;
  bool confirmed = false;
  const WatertightRay wray(ray);
  traverse(
      *this, ray,
      [&](std::uint32_t node, float, float) {
        const KdNode& n = nodes_[node];
        const std::uint32_t leaf = leaf_of_node_[node];
        const std::uint32_t end = n.first_triangle() + n.triangle_count();
        for (std::uint32_t i = n.first_triangle(); i < end; ++i) {
          const std::uint32_t tri = indices_[i];
          TriangleHit h;
          if (!intersect_watertight(wray, triangles_[tri], ray.tmin, best.t, h)) continue;
          const bool closer = h.t < best.t || (h.t == best.t && tri < best.triangle) || !best.hit();
          const bool same = h.t == best.t && tri == best.triangle;
          if (!closer && !(same && !confirmed)) continue;
          const Vec3f p = ray.org + ray.dir * h.t;
          const bool here = inside_widened(leaves_[leaf].cell, p, confirm_tolerance_);
          if (same && !here) continue;  // already recorded elsewhere; this leaf is no better
          best.t = h.t;
          best.u = h.u;
          best.v = h.v;
          best.triangle = tri;
          best.leaf = leaf;
          confirmed = here;
        }
        // No early exit here: leaf intervals overlap by the rounding allowance, so a later leaf
        // may still hold a hit a few ulps closer; the traversal skips every node whose
        // interval starts beyond the best hit.
        return true;
      },
      [&] { return best.t; });
  if (!best.hit()) best.t = ray.tmax;
  return best;
}

bool KdTree::occluded(const Ray& ray) const {
  bool blocked = false;
  const WatertightRay wray(ray);
  traverse(
      *this, ray,
      [&](std::uint32_t node, float, float) {
        const KdNode& n = nodes_[node];
        const std::uint32_t end = n.first_triangle() + n.triangle_count();
        TriangleHit h;
        for (std::uint32_t i = n.first_triangle(); i < end; ++i)
          if (intersect_watertight(wray, triangles_[indices_[i]], ray.tmin, ray.tmax, h)) {
            blocked = true;
            return false;
          }
        return true;
      },
      [&] { return ray.tmax; });
  return blocked;
}

void KdTree::intersect(std::span<const Ray> rays, std::span<RayHit> hits) const {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const auto& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) hits[i] = intersect(rays[i]);
  });
}

void KdTree::occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const auto& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) blocked[i] = occluded(rays[i]) ? 1 : 0;
  });
}

}  // namespace lvbrt
