// The kd-tree against Embree 3 on the shared scenes: camera rays at 1920x1080, shadow rays from
// the camera hits to every light, and 1M random rays. Disagreements must be rare (< 0.01%) and
// grazing: near a triangle edge, or a ray nearly in the triangle's plane. Distances agree to a
// relative 1e-4 (or 1e-5 of the scene size right next to the ray origin).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "lvbrt/accel/embree_scene.h"
#include "lvbrt/accel/kdtree.h"
#include "lvbrt/io/scene_loader.h"
#include "lvbrt/render/ray_sets.h"
#include "support/test_scenes.h"

namespace lvbrt {
namespace {

// Unoptimized builds (Debug, sanitizers) check every 64th ray.
#ifdef NDEBUG
constexpr std::size_t kStride = 1;
#else
constexpr std::size_t kStride = 64;
#endif

std::vector<Ray> every_nth(const std::vector<Ray>& rays, std::size_t n) {
  std::vector<Ray> out;
  for (std::size_t i = 0; i < rays.size(); i += n) out.push_back(rays[i]);
  return out;
}

// Grazing: the hit is within 1e-3 (barycentric) of an edge, or the ray meets the plane at
// less than about 0.06 degrees.
bool grazing(const TriangleVertices& tri, const Ray& ray) {
  TriangleHit h;
  const WatertightRay w(ray);
  Ray unbounded = ray;
  unbounded.tmin = -std::numeric_limits<float>::infinity();
  unbounded.tmax = std::numeric_limits<float>::infinity();
  if (!intersect_watertight(w, tri, unbounded.tmin, unbounded.tmax, h)) return true;  // only near an edge
  const double edge = std::min({double(h.u), double(h.v), 1.0 - h.u - h.v});
  const Vec3d n = normalize(Vec3d(cross(tri.b - tri.a, tri.c - tri.a)));
  const double cosine = std::abs(dot(n, normalize(Vec3d(ray.dir))));
  return edge < 1e-3 || cosine < 1e-3;
}

struct Tally {
  std::size_t rays = 0, disagreements = 0, not_grazing = 0, distance_mismatches = 0;
};

void report(const char* what, const Tally& t) {
  std::printf("  %-7s %9zu rays, %zu disagreements (%.5f%%), %zu distance mismatches, %zu not grazing\n", what,
              t.rays, t.disagreements, 100.0 * double(t.disagreements) / double(std::max<std::size_t>(t.rays, 1)),
              t.distance_mismatches, t.not_grazing);
}

void compare_closest(const KdTree& kd, const EmbreeScene& embree, const std::vector<Ray>& rays, Tally& tally,
                     std::vector<RayHit>* kd_hits = nullptr) {
  const float diag = length(kd.bounds().extent());
  std::vector<RayHit> a(rays.size()), b(rays.size());
  kd.intersect(rays, a);
  embree.intersect(rays, b);
  const auto& tris = kd.triangles();
  int listed = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    ++tally.rays;
    const bool mismatch_hit = a[i].hit() != b[i].hit();
    // Relative 1e-4 of the distance, or 1e-5 of the scene size for hits next to the origin,
    // where the two algorithms' rounding (relative to the coordinates) dominates.
    const float len = length(rays[i].dir);
    const bool mismatch_t = !mismatch_hit && a[i].hit() &&
                            std::abs(a[i].t - b[i].t) * len > std::max(1e-4f * std::abs(b[i].t) * len, 1e-5f * diag);
    if (!mismatch_hit && !mismatch_t) continue;
    ++(mismatch_hit ? tally.disagreements : tally.distance_mismatches);
    bool graze = false;
    for (const RayHit* h : {&a[i], &b[i]})
      if (h->hit()) graze = graze || grazing(tris[h->triangle], rays[i]);
    tally.not_grazing += !graze;
    if (listed++ < 5)
      std::printf("    ray %zu: kd %s t=%g tri=%u, embree %s t=%g tri=%u%s\n", i, a[i].hit() ? "hit" : "miss", a[i].t,
                  a[i].triangle, b[i].hit() ? "hit" : "miss", b[i].t, b[i].triangle, graze ? " (grazing)" : "");
  }
  if (kd_hits) *kd_hits = std::move(a);
}

void compare_occluded(const KdTree& kd, const EmbreeScene& embree, const std::vector<Ray>& rays, Tally& tally) {
  std::vector<std::uint8_t> a(rays.size()), b(rays.size());
  kd.occluded(rays, a);
  embree.occluded(rays, b);
  int listed = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    ++tally.rays;
    if (a[i] == b[i]) continue;
    ++tally.disagreements;
    // The blocker the blocking engine sees decides whether the case is grazing.
    const RayHit h = a[i] ? kd.intersect(rays[i]) : embree.intersect(rays[i]);
    const bool graze = !h.hit() || grazing(kd.triangles()[h.triangle], rays[i]);
    tally.not_grazing += !graze;
    if (listed++ < 5)
      std::printf("    shadow ray %zu: kd %s, embree %s%s\n", i, a[i] ? "blocked" : "clear", b[i] ? "blocked" : "clear",
                  graze ? " (grazing)" : "");
  }
}

void check_scene(const std::string& spec) {
  Diagnostics diag;
  const Scene scene = snapshot(load_scene(spec, {}, diag), 0);
  const std::vector<TriangleVertices> tris = scene.triangle_vertices();
#ifdef NDEBUG
  const KdTree kd = KdTree::build(tris);
#else
  const KdTree kd = KdTree::build(tris, kdtree_preset("pbrt"));  // builds 3x faster unoptimized
#endif
  const EmbreeScene embree(tris);
  std::printf("%s: %zu triangles, %zu leaves\n", spec.c_str(), tris.size(), kd.stats().leaves);

  Tally camera, shadow, random;
  const std::vector<Ray> primary = every_nth(camera_rays(scene.camera, 1920, 1080), kStride);
  std::vector<RayHit> hits;
  compare_closest(kd, embree, primary, camera, &hits);
  compare_occluded(kd, embree, shadow_rays(primary, hits, scene.lights), shadow);
  compare_closest(kd, embree, random_rays(scene.bounds(), 1000000 / kStride, 7), random);
  report("camera", camera);
  report("shadow", shadow);
  report("random", random);
  for (const Tally* t : {&camera, &shadow, &random}) {
    EXPECT_LE(double(t->disagreements + t->distance_mismatches), 1e-4 * double(t->rays));
    EXPECT_EQ(t->not_grazing, 0u);
  }
  EXPECT_GT(shadow.rays, primary.size() / 4);  // the camera sees the scene
}

TEST(KdTreeVsEmbree, Kitchen) {
  LVBRT_REQUIRE_SCENE(path, "bart/kitchen/kitchen.aff");
  check_scene(path.string());
}

TEST(KdTreeVsEmbree, RobotsPaper) {
  LVBRT_REQUIRE_SCENE(path, "bart/robots/robots_paper.aff");
  check_scene(path.string());
}

TEST(KdTreeVsEmbree, BunnyAff) {
  LVBRT_REQUIRE_SCENE(path, "stanford-bunny/bunny.aff");
  check_scene(path.string());
}

TEST(KdTreeVsEmbree, BuiltinCity) { check_scene("builtin:city"); }

}  // namespace
}  // namespace lvbrt
