#pragma once
// Ray directions of the Whitted model and the self-intersection-free ray origin offset.
// Pure functions on float vectors: what the renderer uses and the unit tests check.

#include <algorithm>
#include <cmath>
#include <optional>

#include "lvbrt/geometry/vec.h"

namespace lvbrt {

/// Mirror direction of `d` about the unit normal `n` (either side): d - 2(d·n)n.
inline Vec3f reflect(const Vec3f& d, const Vec3f& n) { return d - n * (2.0f * dot(d, n)); }

/// Refracted direction of the unit direction `d` through a surface with unit normal `n` facing
/// the incoming ray (dot(d, n) <= 0), where eta = n_incident / n_transmitted (Snell's law in
/// vector form). Empty on total internal reflection (eta·sin(theta_i) > 1).
inline std::optional<Vec3f> refract(const Vec3f& d, const Vec3f& n, float eta) {
  const float cos_i = -dot(d, n);
  const float sin2_t = eta * eta * std::max(0.0f, 1.0f - cos_i * cos_i);
  if (sin2_t > 1.0f) return std::nullopt;
  const float cos_t = std::sqrt(1.0f - sin2_t);
  return normalize(d * eta + n * (eta * cos_i - cos_t));
}

/// `n` flipped, if needed, to lie on the side of `toward` (dot(result, toward) >= 0).
inline Vec3f face_toward(const Vec3f& n, const Vec3f& toward) { return dot(n, toward) < 0 ? -n : n; }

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
