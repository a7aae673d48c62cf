#include "lvbrt/geometry/transform.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lvbrt {
namespace {

void expect_vec_near(const Vec3d& a, const Vec3d& b, double tol = 1e-12) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Transform, RotationIsRightHanded) {
  const Transform r = Transform::rotate(Vec3d{0, 0, 1}, 90);
  expect_vec_near(r.apply_vector({1, 0, 0}), {0, 1, 0});
  expect_vec_near(Transform::rotate(Vec3d{1, 0, 0}, 90).apply_vector({0, 1, 0}), {0, 0, 1});
  expect_vec_near(Transform::rotate(Vec3d{0, 1, 0}, 90).apply_vector({0, 0, 1}), {1, 0, 0});
}

TEST(Transform, AxisIsNormalized) {
  const Transform a = Transform::rotate(Vec3d{0, 0, 5}, 30);
  const Transform b = Transform::rotate(Vec3d{0, 0, 1}, 30);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(a(i, j), b(i, j), 1e-15);
  EXPECT_NEAR(a.determinant(), 1.0, 1e-12);
}

TEST(Transform, CompositionAppliesRightmostFirst) {
  const Transform m = Transform::translate({1, 2, 3}) * Transform::scale({2, 2, 2});
  expect_vec_near(m.apply_point({1, 1, 1}), {3, 4, 5});
  expect_vec_near(m.apply_vector({1, 1, 1}), {2, 2, 2});  // vectors ignore translation
}

TEST(Transform, NormalsStayPerpendicularToTransformedTangents) {
  const Transform m = Transform::rotate(Vec3d{1, 2, 3}, 37) * Transform::scale({3, 0.5, 2});
  const Vec3d n = normalize(Vec3d{1, 1, 1});
  const Vec3d t1 = cross(n, Vec3d{1, 0, 0}), t2 = cross(n, t1);
  const Vec3d mn = m.apply_normal(n);
  EXPECT_NEAR(dot(mn, m.apply_vector(t1)), 0, 1e-12);
  EXPECT_NEAR(dot(mn, m.apply_vector(t2)), 0, 1e-12);
  EXPECT_GT(dot(mn, m.apply_vector(n)), 0);  // still on the same side
}

TEST(Transform, MirrorHasNegativeDeterminantAndNormalKeepsOrientation) {
  const Transform m = Transform::scale({-1, 1, 1});
  EXPECT_LT(m.determinant(), 0);
  // A normal along +x of a surface becomes -x: the mirror image of an outward normal.
  expect_vec_near(normalize(m.apply_normal({1, 0, 0})), {-1, 0, 0});
}

TEST(Quaternion, MatrixMatchesAxisAngle) {
  const Quat q = quat_from_axis_angle(normalize(Vec3d{1, 1, 0}), 1.1);
  const Transform a = Transform::rotate(q);
  const Transform b = Transform::rotate(Vec3d{1, 1, 0}, 1.1 * 180 / 3.14159265358979323846);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(a(i, j), b(i, j), 1e-12);
}

TEST(Quaternion, LogExpRoundTripAndSlerpEnds) {
  const Quat q = quat_from_axis_angle(normalize(Vec3d{0.3, -0.5, 0.8}), 2.0);
  const Quat back = quat_exp(quat_log(q));
  EXPECT_NEAR(back.w, q.w, 1e-12);
  EXPECT_NEAR(back.x, q.x, 1e-12);
  const Quat p = quat_from_axis_angle({0, 0, 1}, 0.2);
  const Quat s0 = slerp(p, q, 0), s1 = slerp(p, q, 1);
  EXPECT_NEAR(s0.w, p.w, 1e-12);
  EXPECT_NEAR(s1.z, q.z, 1e-12);
  // Halfway between two rotations about one axis is the mean angle.
  const Quat h = slerp(quat_from_axis_angle({0, 0, 1}, 0.2), quat_from_axis_angle({0, 0, 1}, 1.0), 0.5);
  EXPECT_NEAR(2 * std::atan2(h.z, h.w), 0.6, 1e-12);
}

}  // namespace
}  // namespace lvbrt
