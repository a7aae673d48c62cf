#pragma once
// Affine transforms as 4x4 matrices acting on column vectors (p' = M p).

#include <array>

#include "lvbrt/geometry/quaternion.h"
#include "lvbrt/geometry/vec.h"

namespace lvbrt {

class Transform {
 public:
  /// Identity.
  Transform() = default;
  /// Row-major elements m[row][col]; the last row must be (0 0 0 1).
  explicit Transform(const std::array<std::array<double, 4>, 4>& m) : m_(m) {}

  static Transform translate(const Vec3d& t);
  static Transform scale(const Vec3d& s);
  /// Right-handed rotation of angle_deg degrees about axis (normalized here; must be non-zero).
  static Transform rotate(const Vec3d& axis, double angle_deg);
  /// Rotation matrix of a unit quaternion (aff-format.md §5.3 step 4).
  static Transform rotate(const Quat& q);

  friend Transform operator*(const Transform& a, const Transform& b);
  friend bool operator==(const Transform&, const Transform&) = default;

  Vec3d apply_point(const Vec3d& p) const;
  Vec3d apply_vector(const Vec3d& v) const;
  /// Transforms a normal with the inverse transpose of the linear part (not normalized).
  Vec3d apply_normal(const Vec3d& n) const;

  /// Determinant of the linear 3x3 part; negative means the transform mirrors (flips winding).
  double determinant() const;
  bool is_identity() const { return *this == Transform(); }
  double operator()(int row, int col) const { return m_[row][col]; }

 private:
  std::array<std::array<double, 4>, 4> m_{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}};
};

}  // namespace lvbrt
