#pragma once
// The self-intersection-free origin of a ray leaving a surface: shared by the renderer and
// the simulator's shader, so both trace the same secondary and shadow rays, and by LVB,
// whose margin covers the offset.

#include <algorithm>
#include <cmath>

#include "lvbrt/geometry/vec.h"

namespace lvbrt {

/// Relative size of the self-intersection margin: 2^-16 (128 units in the last place) of the
/// largest coordinate magnitude involved in a hit.
inline constexpr float kRayEpsilon = 1.0f / 65536.0f;

/// The self-intersection margin of a hit: kRayEpsilon times the largest absolute coordinate of
/// the hit point and of the triangle's corners. The rounding error of a computed hit point (and
/// of the ray-triangle test that a new ray runs against neighbouring triangles) is bounded by a
/// few ulps of exactly these magnitudes, in every component: a per-component margin (as in
/// Wächter & Binder, Ray Tracing Gems ch. 6) fails on a wall at x = 0 in a scene spanning 500.
inline float ray_epsilon(const Vec3f& p, const Vec3f& a, const Vec3f& b, const Vec3f& c) {
  const auto m = [](const Vec3f& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); };
  return kRayEpsilon * std::max({m(p), m(a), m(b), m(c), 1e-30f});
}

/// `p` moved by `epsilon` along the unit geometric normal `n`, which must point to the side the
/// new ray leaves on. New rays then also start at tmin = epsilon, which skips surfaces that
/// meet at p (concave edges), where the offset alone leaves the origin on the other plane.
inline Vec3f offset_ray_origin(const Vec3f& p, const Vec3f& n, float epsilon) { return p + n * epsilon; }

}  // namespace lvbrt
