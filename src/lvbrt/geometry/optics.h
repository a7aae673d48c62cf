#pragma once
// Ray directions of the Whitted model (the self-intersection-free origin offset is
// geometry/ray_offset.h). Pure functions on float vectors: what the renderer uses and the unit
// tests check.

#include <algorithm>
#include <cmath>
#include <optional>

#include "lvbrt/geometry/ray_offset.h"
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

}  // namespace lvbrt
