// The kd-tree against Embree 3 and the exact reference on the shared scenes: camera rays at
// 1920x1080, shadow rays from the camera hits to every light, and 1M random rays. Every ray on
// which the two engines disagree (hit or miss, triangle, t beyond a relative 1e-4, blocked or
// clear) is judged in exact arithmetic (support/ray_judge.h): our answer must be the exact one
// or differ from it only by an edge the ray passes within rounding of, never wrong. Embree's
// verdicts on the same rays are counted and printed: its measured error. A sample of the rays
// both agree on is judged too, for errors the two would share.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "lvbrt/accel/embree_scene.h"
#include "lvbrt/accel/kdtree.h"
#include "lvbrt/io/scene_loader.h"
#include "lvbrt/render/ray_sets.h"
#include "support/ray_judge.h"
#include "support/test_scenes.h"

namespace lvbrt {
namespace {

using testing::Judgement;
using testing::Verdict;
using testing::VerdictTally;

// Unoptimized builds (Debug, sanitizers) check every 64th ray.
#ifdef NDEBUG
constexpr std::size_t kStride = 1;
#else
constexpr std::size_t kStride = 64;
#endif
constexpr std::size_t kSampleEvery = 20011;  // agreeing rays judged too (a prime: no pattern)

std::vector<Ray> every_nth(const std::vector<Ray>& rays, std::size_t n) {
  std::vector<Ray> out;
  for (std::size_t i = 0; i < rays.size(); i += n) out.push_back(rays[i]);
  return out;
}

struct Tally {
  std::size_t rays = 0;
  std::size_t disagreements = 0;  // hit or miss, t beyond a relative 1e-4, blocked or clear
  std::size_t other_triangle = 0;  // both hit at the same t (within 1e-4) but on different triangles
  std::size_t judged = 0, sampled = 0;
  VerdictTally kd, embree;  // kd over everything judged, Embree over the judged differences
};

void report(const char* what, const Tally& t) {
  std::printf(
      "  %-7s %9zu rays: %zu disagreements (%.5f%%), %zu on another triangle at the same t; judged %zu (%zu of them "
      "agreeing samples): kd-tree %llu exact, %llu beside an edge, %llu wrong; Embree %llu exact, %llu beside an "
      "edge, %llu wrong\n",
      what, t.rays, t.disagreements, 100.0 * double(t.disagreements) / double(std::max<std::size_t>(t.rays, 1)),
      t.other_triangle, t.judged, t.sampled, static_cast<unsigned long long>(t.kd.exact),
      static_cast<unsigned long long>(t.kd.beside_edge), static_cast<unsigned long long>(t.kd.wrong),
      static_cast<unsigned long long>(t.embree.exact), static_cast<unsigned long long>(t.embree.beside_edge),
      static_cast<unsigned long long>(t.embree.wrong));
}

// Prints the first few judged cases that were not exact.
void note(const char* engine, std::size_t ray, const Judgement& j, int& listed) {
  if (j.verdict == Verdict::kExact || listed >= 6) return;
  ++listed;
  std::printf("    ray %zu, %s %s: %s\n", ray, engine, testing::to_string(j.verdict), j.detail.c_str());
}

// Differences on the triangle alone are judged up to this many per ray set, evenly spread
// (exact ties between coincident triangles can number tens of thousands).
constexpr std::size_t kOtherTriangleJudged = 3000;

void compare_closest(const KdTree& kd, const EmbreeScene& embree, const std::vector<Ray>& rays, Tally& tally,
                     std::vector<RayHit>* kd_hits = nullptr) {
  const float diag = length(kd.bounds().extent());
  std::vector<RayHit> a(rays.size()), b(rays.size());
  kd.intersect(rays, a);
  embree.intersect(rays, b);
  const auto& tris = kd.triangles();
  std::vector<std::size_t> judge, other;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    ++tally.rays;
    // t: relative 1e-4, or 1e-5 of the scene size for hits next to the origin, where the two
    // algorithms' rounding (relative to the coordinates) dominates.
    const float len = length(rays[i].dir);
    const bool differ = a[i].hit() != b[i].hit() ||
                        (a[i].hit() && std::abs(a[i].t - b[i].t) * len >
                                           std::max(1e-4f * std::abs(b[i].t) * len, 1e-5f * diag));
    if (differ) {
      ++tally.disagreements;
      judge.push_back(i);
    } else if (a[i].hit() && a[i].triangle != b[i].triangle) {
      ++tally.other_triangle;
      other.push_back(i);
    } else if (i % kSampleEvery == 0) {
      ++tally.sampled;
      judge.push_back(i);
    }
  }
  const std::size_t step = std::max<std::size_t>(1, (other.size() + kOtherTriangleJudged - 1) / kOtherTriangleJudged);
  for (std::size_t k = 0; k < other.size(); k += step) judge.push_back(other[k]);
  int listed = 0;
  for (const std::size_t i : judge) {
    ++tally.judged;
    const Judgement ours = testing::judge_closest(tris, rays[i], a[i]);
    tally.kd.add(ours.verdict);
    EXPECT_NE(ours.verdict, Verdict::kWrong) << "ray " << i << ": " << ours.detail;
    note("kd-tree", i, ours, listed);
    if (a[i].hit() == b[i].hit() && a[i].triangle == b[i].triangle && a[i].t == b[i].t) continue;
    const Judgement theirs = testing::judge_closest(tris, rays[i], b[i]);
    tally.embree.add(theirs.verdict);
    note("Embree", i, theirs, listed);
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
    const bool differ = a[i] != b[i];
    if (!differ && i % kSampleEvery != 0) continue;
    ++(differ ? tally.disagreements : tally.sampled);
    ++tally.judged;
    const Judgement ours = testing::judge_occluded(kd.triangles(), rays[i], a[i]);
    tally.kd.add(ours.verdict);
    EXPECT_NE(ours.verdict, Verdict::kWrong) << "shadow ray " << i << ": " << ours.detail;
    note("kd-tree", i, ours, listed);
    if (!differ) continue;
    const Judgement theirs = testing::judge_occluded(kd.triangles(), rays[i], b[i]);
    tally.embree.add(theirs.verdict);
    note("Embree", i, theirs, listed);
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
    EXPECT_LE(double(t->disagreements), 1e-4 * double(t->rays));
    EXPECT_EQ(t->kd.wrong, 0u);
    EXPECT_GT(t->sampled, 0u);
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
