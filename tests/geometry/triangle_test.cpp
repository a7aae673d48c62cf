// The watertight test against the exact reference: its t error bound holds, and hits next to
// a segment's ends are decided as exact arithmetic decides them.

#include "lvbrt/geometry/triangle.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/exact_ray.h"
#include "support/random_geometry.h"

namespace lvbrt {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// robots_paper.aff, 1920x1080, shadow ray 8,929,094 of the kd-tree vs Embree test: from a
// point 0.6 mm under a pavement's plane (y = 0.15) to lamp 2, exactly blocked by the pavement
// at t = 1.0017e-4, just past the start offset tmin = 1e-4. The float t of the watertight test
// cancels terms of about 5 (the triangle spans 58 m along the ray) and lands below tmin.
TEST(Watertight, BlockerJustPastTheStartOffset) {
  Ray ray;
  ray.org = {-20.3583736f, 0.149413943f, -244.600006f};
  ray.dir = {9.85837364f, 5.85058594f, -1.3999939f};
  ray.tmin = 9.99999975e-05f;
  ray.tmax = 0.999899983f;
  const TriangleVertices tri{{-68.0999985f, 0.150000006f, -244.699997f},
                             {-68.1999969f, 0.150000006f, -244.600006f},
                             {-10.0f, 0.150000006f, -244.600006f}};
  const std::optional<testing::ExactHit> exact = testing::exact_intersect(ray, tri);
  ASSERT_TRUE(exact);
  EXPECT_NEAR(exact->t, 1.0017162e-4, 1e-10);
  const WatertightRay w(ray);
  TriangleHit unbounded;
  ASSERT_TRUE(intersect_watertight(w, tri, -kInf, kInf, unbounded));
  EXPECT_LT(unbounded.t, ray.tmin) << "float t alone would call the ray clear";
  EXPECT_LE(std::abs(double(unbounded.t) - exact->t), double(unbounded.err));
  TriangleHit h;
  ASSERT_TRUE(intersect_watertight(w, tri, ray.tmin, ray.tmax, h));
  EXPECT_GE(h.t, ray.tmin);
  EXPECT_LE(std::abs(double(h.t) - exact->t), double(h.err));
  EXPECT_LT(h.err, unbounded.err / 1000) << "the refined t carries the double bound";
}

// Random triangles at several offsets from the origin and sizes, rays at every angle down to
// grazing, each aimed at an interior point: |t - t_exact| <= err on every hit.
TEST(Watertight, ErrorBoundHoldsAgainstExactArithmetic) {
  testing::Rng rng(5);
  int hits = 0;
  double worst = 0;  // largest |t - t_exact| / err
  for (float offset : {0.0f, 10.0f, 1e3f, 1e5f})
    for (float size : {1e-3f, 1.0f, 100.0f})
      for (int i = 0; i < 300; ++i) {
        const Vec3f centre = Vec3f{offset, -offset, offset * 0.5f} + rng.point(-size, size);
        const TriangleVertices tri{centre + rng.point(-size, size), centre + rng.point(-size, size),
                                   centre + rng.point(-size, size)};
        const float b1 = rng.uniform(0.05f, 0.45f), b2 = rng.uniform(0.05f, 0.45f);
        const Vec3f target = tri.a + (tri.b - tri.a) * b1 + (tri.c - tri.a) * b2;
        // Directions from head-on to nearly in the plane.
        const Vec3f n = normalize(cross(tri.b - tri.a, tri.c - tri.a));
        const Vec3f along = normalize(tri.b - tri.a);
        const float tilt = std::pow(10.0f, rng.uniform(-4, 0));
        Ray ray;
        ray.dir = (n * tilt + along * std::sqrt(1 - tilt * tilt)) * (size * rng.uniform(0.5f, 20));
        ray.org = target - ray.dir * rng.uniform(0.01f, 3);
        ray.tmin = -kInf;
        ray.tmax = kInf;
        TriangleHit h;
        if (!intersect_watertight(WatertightRay(ray), tri, ray.tmin, ray.tmax, h)) continue;
        const std::optional<testing::ExactHit> exact = testing::exact_intersect(ray, tri);
        ASSERT_TRUE(exact) << "offset " << offset << " size " << size << " ray " << i;
        ++hits;
        const double off = std::abs(double(h.t) - exact->t);
        ASSERT_LE(off, double(h.err)) << "offset " << offset << " size " << size << " ray " << i << " tilt " << tilt;
        if (h.err > 0) worst = std::max(worst, off / double(h.err));
      }
  EXPECT_GT(hits, 2500);
  std::printf("  %d hits, largest error %.3f of its bound\n", hits, worst);
}

// Segments that start or end within a few float ulps of a triangle's exact t: the decision is
// exact arithmetic's in every case (t is refined in double there).
TEST(Watertight, SegmentEndsNextToAHitAreDecidedExactly) {
  testing::Rng rng(9);
  int decided = 0, blocked = 0;
  for (int i = 0; i < 4000; ++i) {
    const float offset = i % 2 ? 0.0f : 200.0f;
    const Vec3f centre = Vec3f{offset, 0, -offset} + rng.point(-1, 1);
    const float size = rng.uniform(0.1f, 50);
    const TriangleVertices tri{centre + rng.point(-size, size), centre + rng.point(-size, size),
                               centre + rng.point(-size, size)};
    const float b1 = rng.uniform(0.05f, 0.45f), b2 = rng.uniform(0.05f, 0.45f);
    const Vec3f target = tri.a + (tri.b - tri.a) * b1 + (tri.c - tri.a) * b2;
    Ray ray;
    ray.org = target + rng.point(-1, 1) * rng.uniform(1e-4f, 1);
    ray.dir = rng.point(-10, 10);
    // tmin or tmax a few ulps around the exact t of the triangle's plane.
    const std::optional<testing::ExactHit> plane = testing::exact_plane_hit(ray, tri);
    if (!plane || plane->edge < 0.01) continue;
    float end = static_cast<float>(plane->t);
    for (int k = static_cast<int>(rng.uniform(-4, 4)); k != 0; k += k > 0 ? -1 : 1)
      end = std::nextafter(end, k > 0 ? kInf : -kInf);
    if (i % 4 < 2) {
      ray.tmin = end;
      ray.tmax = kInf;
    } else {
      ray.tmin = -kInf;
      ray.tmax = end;
    }
    TriangleHit h;
    const bool got = intersect_watertight(WatertightRay(ray), tri, ray.tmin, ray.tmax, h);
    const bool exact = testing::exact_intersect(ray, tri).has_value();
    ASSERT_EQ(got, exact) << "ray " << i << " exact plane t " << plane->t << " end " << end;
    ++decided;
    blocked += got;
  }
  EXPECT_GT(decided, 3000);
  EXPECT_GT(blocked, decided / 4);
  EXPECT_LT(blocked, decided * 3 / 4);
}

}  // namespace
}  // namespace lvbrt
