#include "lvbrt/geometry/transform.h"

#include <cmath>
#include <numbers>

namespace lvbrt {

Transform Transform::translate(const Vec3d& t) {
  return Transform({{{1, 0, 0, t.x}, {0, 1, 0, t.y}, {0, 0, 1, t.z}, {0, 0, 0, 1}}});
}

Transform Transform::scale(const Vec3d& s) {
  return Transform({{{s.x, 0, 0, 0}, {0, s.y, 0, 0}, {0, 0, s.z, 0}, {0, 0, 0, 1}}});
}

Transform Transform::rotate(const Vec3d& axis, double angle_deg) {
  return rotate(quat_from_axis_angle(normalize(axis), angle_deg * std::numbers::pi / 180.0));
}

Transform Transform::rotate(const Quat& q) {
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  return Transform({{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y), 0},
                     {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x), 0},
                     {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y), 0},
                     {0, 0, 0, 1}}});
}

Transform operator*(const Transform& a, const Transform& b) {
  std::array<std::array<double, 4>, 4> r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a.m_[i][k] * b.m_[k][j];
      r[i][j] = s;
    }
  return Transform(r);
}

Vec3d Transform::apply_point(const Vec3d& p) const {
  return {m_[0][0] * p.x + m_[0][1] * p.y + m_[0][2] * p.z + m_[0][3],
          m_[1][0] * p.x + m_[1][1] * p.y + m_[1][2] * p.z + m_[1][3],
          m_[2][0] * p.x + m_[2][1] * p.y + m_[2][2] * p.z + m_[2][3]};
}

Vec3d Transform::apply_vector(const Vec3d& v) const {
  return {m_[0][0] * v.x + m_[0][1] * v.y + m_[0][2] * v.z,
          m_[1][0] * v.x + m_[1][1] * v.y + m_[1][2] * v.z,
          m_[2][0] * v.x + m_[2][1] * v.y + m_[2][2] * v.z};
}

Vec3d Transform::apply_normal(const Vec3d& n) const {
  // The inverse transpose equals the cofactor matrix divided by the determinant; the
  // division only scales the normal, and normals are normalized later, so the cofactor
  // matrix alone is used (it also stays defined for singular transforms). The sign of the
  // determinant is kept so a mirrored normal still points to the mirrored front side.
  const auto& m = m_;
  const double c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
  const double c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
  const double c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
  const double c10 = m[0][2] * m[2][1] - m[0][1] * m[2][2];
  const double c11 = m[0][0] * m[2][2] - m[0][2] * m[2][0];
  const double c12 = m[0][1] * m[2][0] - m[0][0] * m[2][1];
  const double c20 = m[0][1] * m[1][2] - m[0][2] * m[1][1];
  const double c21 = m[0][2] * m[1][0] - m[0][0] * m[1][2];
  const double c22 = m[0][0] * m[1][1] - m[0][1] * m[1][0];
  const double sign = determinant() < 0 ? -1.0 : 1.0;
  return Vec3d{c00 * n.x + c01 * n.y + c02 * n.z, c10 * n.x + c11 * n.y + c12 * n.z,
               c20 * n.x + c21 * n.y + c22 * n.z} *
         sign;
}

double Transform::determinant() const {
  const auto& m = m_;
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

}  // namespace lvbrt
