#include "lvbrt/scene/tessellate.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lvbrt {
namespace {

// Signed volume of a closed mesh: positive when every triangle winds counter-clockwise
// seen from outside.
double signed_volume(const MeshSource& m) {
  double v = 0;
  for (const MeshTriangle& t : m.triangles)
    v += dot(m.positions[t.v[0]], cross(m.positions[t.v[1]], m.positions[t.v[2]])) / 6;
  return v;
}

TEST(Tessellate, BoxIsClosedAndOutwardWound) {
  MeshSource m;
  append_box(m, {1, 2, 3}, {2, 4, 7});
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_NEAR(signed_volume(m), 1 * 2 * 4, 1e-12);
}

TEST(Tessellate, SphereApproachesTheVolumeAndNormalsPointOut) {
  MeshSource m;
  append_sphere(m, {0, 0, 0}, 2, 96);
  const double exact = 4.0 / 3.0 * 3.14159265358979323846 * 8;
  EXPECT_NEAR(signed_volume(m), exact, exact * 2e-3);
  for (const MeshTriangle& t : m.triangles) {
    const Vec3d g = cross(m.positions[t.v[1]] - m.positions[t.v[0]], m.positions[t.v[2]] - m.positions[t.v[0]]);
    ASSERT_GT(length(g), 0);  // no degenerate pole triangles
    EXPECT_GT(dot(g, m.normals[t.n[0]]), 0);
  }
}

TEST(Tessellate, InsideOnlySphereFlipsWindingAndNormals) {
  MeshSource m;
  append_sphere(m, {0, 0, 0}, -1, 16);
  EXPECT_LT(signed_volume(m), 0);
  EXPECT_LT(dot(m.normals[0] + m.normals[20], m.positions[0] + m.positions[20]), 0);
}

TEST(Tessellate, ConeNormalsAgreeWithWindingAndRadiiAreExact) {
  MeshSource m;
  append_cone(m, {0, 0, 0}, 2, {0, 0, 3}, 1, 32);
  EXPECT_EQ(m.triangles.size(), 64u);
  for (const MeshTriangle& t : m.triangles) {
    const Vec3d g = cross(m.positions[t.v[1]] - m.positions[t.v[0]], m.positions[t.v[2]] - m.positions[t.v[0]]);
    EXPECT_GT(dot(g, m.normals[t.n[0]]), 0);
  }
  for (const Vec3d& p : m.positions) {
    const double r = std::hypot(p.x, p.y);
    EXPECT_NEAR(r, p.z == 0 ? 2.0 : 1.0, 1e-12);
  }
  // The outward normal of a cone narrowing along +z tilts towards +z.
  EXPECT_GT(m.normals[0].z, 0);
}

TEST(Tessellate, PolygonFan) {
  MeshSource m;
  const Vec3d pts[] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 0.5, 0}};
  append_polygon(m, pts);
  ASSERT_EQ(m.triangles.size(), 3u);
  EXPECT_EQ(m.triangles[2].v, (std::array<std::uint32_t, 3>{0, 3, 4}));
  EXPECT_EQ(m.triangles[0].n[0], kNoIndex);
}

}  // namespace
}  // namespace lvbrt
