#pragma once
// Internals shared by the scalar traversal (kdtree_traverse.cpp) and the packet traversal
// (kdtree_packet.cpp). Both must make the same float operations in the same order, so the
// root clip, the tolerances and the closest-hit leaf logic live here once.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

#include "lvbrt/accel/kdtree.h"

namespace lvbrt::kd_detail {

inline constexpr int kStackSize = 64;  // depth_limit() caps depth at 60

// Relative error allowed in computed plane-crossing times (about 8 float ulps).
inline constexpr float kTimeTolerance = 1e-6f;

// Triangle indices of a leaf node, from the node itself (no leaf-id lookup on the walk).
inline std::span<const std::uint32_t> node_triangles(const KdTree& tree, const KdNode& n) {
  return std::span<const std::uint32_t>(tree.triangle_indices()).subspan(n.first_triangle(), n.triangle_count());
}

// Clips [tmin, tmax] to the box; false when the ray misses it.
inline bool clip_to_box(const Ray& ray, const Vec3f& inv_dir, const Aabbf& box, float& t0, float& t1) {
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
inline float box_scale(const Aabbf& box, const Ray& ray, const Vec3f& inv_dir) {
  float s = 0;
  for (int k = 0; k < 3; ++k)
    if (ray.dir[k] != 0.0f)
      s = std::max(s, std::max({std::abs(box.lo[k]), std::abs(box.hi[k]), std::abs(ray.org[k])}) * std::abs(inv_dir[k]));
  return s;
}

inline bool inside_widened(const Aabbf& box, const Vec3f& p, float tol) {
  for (int k = 0; k < 3; ++k)
    if (!(p[k] >= box.lo[k] - tol && p[k] <= box.hi[k] + tol)) return false;
  return true;
}

inline Vec3f inverse_direction(const Ray& ray) { return {1.0f / ray.dir.x, 1.0f / ray.dir.y, 1.0f / ray.dir.z}; }

// The ray's interval inside the tree's box, widened by the rounding allowance (flat scenes
// give t0 == t1); false when the ray misses the tree.
inline bool root_interval(const KdTree& tree, const Ray& ray, const Vec3f& inv_dir, float& t0, float& t1) {
  if (tree.nodes().empty() || tree.bounds().empty()) return false;
  if (!clip_to_box(ray, inv_dir, tree.bounds(), t0, t1)) return false;
  const float slack = kTimeTolerance * (std::abs(t0) + std::abs(t1) + box_scale(tree.bounds(), ray, inv_dir));
  t0 = std::max(ray.tmin, t0 - slack);
  t1 += slack;
  return true;
}

/// The closest hit so far and whether its leaf contains the hit point. Hits are ordered by t;
/// two whose t lie within their error bounds of each other (coincident or crossing surfaces)
/// are ordered by their t recomputed in double, and those equal within double's error bounds
/// too (an exact tie: a shared edge or vertex) by the lower triangle index.
struct ClosestHitState {
  RayHit best;
  float err = 0;  // best.t's rounding-error bound (TriangleHit::err)
  bool confirmed = false;
  ClosestHitState() = default;
  explicit ClosestHitState(const Ray& ray) { best.t = ray.tmax; }

  /// The farthest t at which a hit may still come before the best one: the far end of the
  /// traversal and of the triangle tests (the segment's end while there is no hit).
  float frontier() const { return best.t + err; }

  /// Offers hit `h` of triangle `tri`, found in leaf `leaf` whose cell is `cell`; returns
  /// whether it became the best. The recorded leaf is the first visited leaf whose cell holds
  /// the hit point.
  bool offer(const KdTree& tree, const Ray& ray, const TriangleHit& h, std::uint32_t tri, std::uint32_t leaf,
             const Aabbf& cell) {
    const bool same = best.hit() && tri == best.triangle;
    if (same ? confirmed : best.hit() && !before_best(tree, ray, h, tri)) return false;
    const Vec3f p = ray.org + ray.dir * h.t;
    const bool here = inside_widened(cell, p, tree.confirm_tolerance());
    if (same && !here) return false;  // already recorded elsewhere; this leaf is no better
    best.t = h.t;
    best.u = h.u;
    best.v = h.v;
    best.triangle = tri;
    best.leaf = leaf;
    err = h.err;
    confirmed = here;
    return true;
  }

 private:
  bool before_best(const KdTree& tree, const Ray& ray, const TriangleHit& h, std::uint32_t tri) const {
    if (h.t + h.err < best.t - err) return true;
    if (h.t - h.err > best.t + err) return false;
    const WatertightRay wray(ray);  // a near tie: rare, so the ray's constants are rebuilt here
    const RefinedT a = watertight_t_double(wray, tree.triangles()[tri]);
    const RefinedT b = watertight_t_double(wray, tree.triangles()[best.triangle]);
    if (a.t + a.err < b.t - b.err) return true;
    if (b.t + b.err < a.t - a.err) return false;
    return tri < best.triangle;  // equal within double rounding too: taken as an exact tie
  }
};

// One triangle of leaf `leaf` (cell `cell`) for the closest hit (ClosestHitState::offer): a
// leaf's step in the traversal, and the intersection unit's pass in the simulator.
inline void closest_hit_triangle(const KdTree& tree, const Ray& ray, const WatertightRay& wray, std::uint32_t tri,
                                 std::uint32_t leaf, const Aabbf& cell, ClosestHitState& state) {
  TriangleHit h;
  if (intersect_watertight(wray, tree.triangles()[tri], ray.tmin, state.frontier(), h, !state.best.hit()))
    state.offer(tree, ray, h, tri, leaf, cell);
}

// Tests one leaf's triangles for the closest hit.
inline void closest_hit_in_leaf(const KdTree& tree, const Ray& ray, const WatertightRay& wray, std::uint32_t node,
                                ClosestHitState& state) {
  const std::uint32_t leaf = tree.leaf_id(node);
  const Aabbf& cell = tree.leaves()[leaf].cell;
  for (const std::uint32_t tri : node_triangles(tree, tree.nodes()[node]))
    closest_hit_triangle(tree, ray, wray, tri, leaf, cell, state);
  // No early exit here: leaf intervals overlap by the rounding allowance, so a later leaf may
  // still hold a hit a few ulps closer; the traversal skips every node whose interval starts
  // beyond the best hit.
}

// Whether the ray is blocked by triangle `tri` on [tmin, tmax] (an any-hit leaf's step).
inline bool any_hit_triangle(const KdTree& tree, const Ray& ray, const WatertightRay& wray, std::uint32_t tri) {
  return blocks_segment(wray, ray, tree.triangles()[tri]);
}

// The first triangle of the leaf hit on [tmin, tmax] (kNoHit: none).
inline std::uint32_t first_hit_in_leaf(const KdTree& tree, const Ray& ray, const WatertightRay& wray, std::uint32_t node) {
  for (const std::uint32_t tri : node_triangles(tree, tree.nodes()[node]))
    if (any_hit_triangle(tree, ray, wray, tri)) return tri;
  return kNoHit;
}

// Whether any triangle of the leaf is hit on [tmin, tmax].
inline bool any_hit_in_leaf(const KdTree& tree, const Ray& ray, const WatertightRay& wray, std::uint32_t node) {
  return first_hit_in_leaf(tree, ray, wray, node) != kNoHit;
}

/// Single-ray queries (kdtree_traverse.cpp); the packet code falls back on them.
RayHit intersect_single(const KdTree& tree, const Ray& ray);
std::uint32_t occluder_single(const KdTree& tree, const Ray& ray);
inline bool occluded_single(const KdTree& tree, const Ray& ray) { return occluder_single(tree, ray) != kNoHit; }

}  // namespace lvbrt::kd_detail
