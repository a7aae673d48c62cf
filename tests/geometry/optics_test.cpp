// Reflection and refraction directions, total internal reflection, and the ray origin offset.

#include <gtest/gtest.h>

#include <cmath>

#include "lvbrt/geometry/optics.h"
#include "lvbrt/geometry/triangle.h"

namespace lvbrt {
namespace {

constexpr float kTol = 1e-6f;

Vec3f unit(float x, float y, float z) { return normalize(Vec3f{x, y, z}); }

void expect_near(const Vec3f& a, const Vec3f& b, float tol = kTol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Optics, ReflectMirrorsAboutTheNormal) {
  const Vec3f n{0, 1, 0};
  expect_near(reflect(unit(1, -1, 0), n), unit(1, 1, 0));
  expect_near(reflect(Vec3f{0, -1, 0}, n), Vec3f{0, 1, 0});
  // Either side of the normal gives the same mirror direction.
  expect_near(reflect(unit(0.3f, -0.8f, 0.2f), -n), reflect(unit(0.3f, -0.8f, 0.2f), n));
  // Angle of incidence equals angle of reflection, tangential part kept.
  const Vec3f d = unit(0.6f, -0.3f, -0.5f), r = reflect(d, unit(0.2f, 1, 0.1f));
  EXPECT_NEAR(length(r), 1.0f, kTol);
  EXPECT_NEAR(dot(r, unit(0.2f, 1, 0.1f)), -dot(d, unit(0.2f, 1, 0.1f)), kTol);
}

TEST(Optics, RefractObeysSnell) {
  const Vec3f n{0, 1, 0};
  for (const float eta : {1.0f / 1.5f, 1.0f / 1.33f, 1.2f}) {
    for (const float deg : {0.0f, 10.0f, 30.0f, 45.0f}) {
      const float a = deg * 3.14159265f / 180;
      const Vec3f d{std::sin(a), -std::cos(a), 0};
      const auto t = refract(d, n, eta);
      ASSERT_TRUE(t.has_value()) << eta << " " << deg;
      EXPECT_NEAR(length(*t), 1.0f, kTol);
      EXPECT_LT(dot(*t, n), 0.0f);                            // goes through the surface
      EXPECT_NEAR(t->x, eta * std::sin(a), 1e-6f);          // sin(theta_t) = eta sin(theta_i)
      EXPECT_NEAR(t->z, 0.0f, kTol);                         // stays in the plane of incidence
    }
  }
  // Index 1: no bending.
  const Vec3f d = unit(0.4f, -0.7f, 0.2f);
  expect_near(*refract(d, n, 1.0f), d);
}

TEST(Optics, TotalInternalReflectionBeyondTheCriticalAngle) {
  const Vec3f n{0, 1, 0};
  const float eta = 1.5f;  // glass to air
  const float critical = std::asin(1 / eta);
  const auto at = [&](float a) { return refract(Vec3f{std::sin(a), -std::cos(a), 0}, n, eta); };
  EXPECT_TRUE(at(critical - 1e-3f).has_value());
  EXPECT_FALSE(at(critical + 1e-3f).has_value());
  EXPECT_FALSE(at(1.2f).has_value());
  // Entering glass never reflects totally.
  EXPECT_TRUE(refract(unit(1, -1e-3f, 0), n, 1 / 1.5f).has_value());
}

TEST(Optics, FaceToward) {
  expect_near(face_toward({0, 0, 1}, {0.1f, 0, -1}), {0, 0, -1});
  expect_near(face_toward({0, 0, 1}, {0.1f, 0, 1}), {0, 0, 1});
}

// A ray leaving the offset origin (with tmin = epsilon) never hits its own triangle, at any
// scale and distance from the origin, including points on a plane through a coordinate zero.
TEST(Optics, OffsetOriginAvoidsSelfIntersection) {
  int checked = 0;
  for (const float scale : {1e-3f, 1.0f, 500.0f, 1e5f}) {
    for (const float shift : {0.0f, 0.37f, 3.0f}) {
      const TriangleVertices tri{{0, -scale, -scale}, {0, scale * 2, -scale * 0.5f}, {shift * scale, 0.3f * scale, scale * 2}};
      const Vec3f n = normalize(cross(tri.b - tri.a, tri.c - tri.a));
      for (int i = 1; i < 50; ++i) {
        const float u = (i % 7) / 10.0f, v = (i % 5) / 10.0f;
        const Vec3f p = tri.a * (1 - u - v) + tri.b * u + tri.c * v;
        const float eps = ray_epsilon(p, tri.a, tri.b, tri.c);
        for (const Vec3f dir : {unit(1, 0.01f * i, 0), unit(0.02f, 1, -0.3f), unit(0.001f, 0.3f, 1)}) {
          const Vec3f side = face_toward(n, dir);
          const Ray ray{offset_ray_origin(p, side, eps), eps, dir, 1e30f};
          TriangleHit h;
          EXPECT_FALSE(intersect_watertight(WatertightRay(ray), tri, ray.tmin, ray.tmax, h))
              << "scale " << scale << " i " << i << " t " << h.t;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

}  // namespace
}  // namespace lvbrt
