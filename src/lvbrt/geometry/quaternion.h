#pragma once
// Unit quaternions for keyframed rotations (aff-format.md §5.3).

#include <algorithm>
#include <cmath>

#include "lvbrt/geometry/vec.h"

namespace lvbrt {

struct Quat {
  double w = 1, x = 0, y = 0, z = 0;

  Vec3d vec() const { return {x, y, z}; }
  friend bool operator==(const Quat&, const Quat&) = default;
};

inline Quat operator*(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
          a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
inline Quat operator*(double s, const Quat& q) { return {s * q.w, s * q.x, s * q.y, s * q.z}; }
inline Quat operator+(const Quat& a, const Quat& b) {
  return {a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Quat operator-(const Quat& q) { return {-q.w, -q.x, -q.y, -q.z}; }
inline double dot(const Quat& a, const Quat& b) {
  return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Quat conjugate(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }
inline Quat normalize(const Quat& q) {
  double n = std::sqrt(dot(q, q));
  return n > 0 ? (1.0 / n) * q : Quat{};
}

/// Rotation by angle_rad about a unit axis.
inline Quat quat_from_axis_angle(const Vec3d& unit_axis, double angle_rad) {
  double s = std::sin(0.5 * angle_rad);
  return {std::cos(0.5 * angle_rad), s * unit_axis.x, s * unit_axis.y, s * unit_axis.z};
}

/// log of a unit quaternion (cos φ, sin φ·n) -> (0, φ·n), returned as the vector part.
inline Vec3d quat_log(const Quat& q) {
  Vec3d v = q.vec();
  double s = length(v);
  if (s < 1e-12) return {0, 0, 0};
  double phi = std::atan2(s, q.w);
  return v * (phi / s);
}

/// exp of the pure quaternion (0, v): (cos|v|, sin|v|·v/|v|).
inline Quat quat_exp(const Vec3d& v) {
  double phi = length(v);
  if (phi < 1e-12) return {1, v.x, v.y, v.z};
  Vec3d n = v * (std::sin(phi) / phi);
  return {std::cos(phi), n.x, n.y, n.z};
}

/// Spherical interpolation without sign flipping; normalized lerp when the quaternions are
/// nearly parallel (sin Ω < 1e-3), where slerp's division loses precision.
inline Quat slerp(const Quat& p, const Quat& q, double u) {
  double c = std::clamp(dot(p, q), -1.0, 1.0);
  double omega = std::acos(c);
  double s = std::sin(omega);
  if (s < 1e-3) return normalize((1 - u) * p + u * q);
  return (std::sin((1 - u) * omega) / s) * p + (std::sin(u * omega) / s) * q;
}

}  // namespace lvbrt
