#pragma once
// The exact reference for ray queries in tests: a ray segment (float origin, direction and
// t range, exactly as stored) against closed triangles (float corners), decided in rational
// arithmetic (GMP) with no rounding at all. Engines round; this is what they approximate.

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "lvbrt/geometry/ray.h"
#include "lvbrt/geometry/triangle.h"

namespace lvbrt::testing {

/// How one exact hit relates to rounding: `t` is the exact distance rounded to double, `edge`
/// the smallest barycentric coordinate (0 on an edge), `cosine` |cos| of the angle between
/// the ray and the plane's normal (0 for a ray in the plane).
struct ExactHit {
  std::uint32_t triangle = std::numeric_limits<std::uint32_t>::max();
  double t = 0, edge = 0, cosine = 0;
  bool coplanar = false;  // the segment lies in the triangle's plane
};

/// Does the closed segment org + t dir, t in [ray.tmin, ray.tmax], meet the closed triangle?
/// Coplanar segments are tested in the plane. Degenerate (zero-area) triangles never hit.
std::optional<ExactHit> exact_intersect(const Ray& ray, const TriangleVertices& tri);

/// Where the ray's line meets the triangle's plane, inside the triangle or not: t, and in
/// `edge` the smallest barycentric coordinate (negative outside). None for a parallel ray.
std::optional<ExactHit> exact_plane_hit(const Ray& ray, const TriangleVertices& tri);

/// Every triangle whose plane the segment meets (t in [tmin, tmax]) within `slack`
/// (barycentric) of the triangle: the hits a float test could report. Index order; `edge` is
/// negative for points outside.
std::vector<ExactHit> exact_near_hits(const Ray& ray, std::span<const TriangleVertices> tris, double slack);

/// The closest hit by brute force: `hit` has the exactly smallest t (the lowest index among
/// ties), `tied` lists every triangle hit at exactly that t (hit.triangle first, then in index
/// order), empty for a miss. Triangles whose box misses the segment's box are skipped (an exact
/// test).
struct ExactClosest {
  ExactHit hit;
  std::vector<std::uint32_t> tied;
  bool found() const { return !tied.empty(); }
};
ExactClosest exact_closest(const Ray& ray, std::span<const TriangleVertices> tris);

/// Every triangle the segment meets, in index order.
std::vector<ExactHit> exact_all_hits(const Ray& ray, std::span<const TriangleVertices> tris);

}  // namespace lvbrt::testing
