// The shaft predicates against brute force: the renderer's own shadow rays (toward_light from
// a hit placed by barycentric interpolation) from many points of the (sub-)triangle, tested
// with the float watertight test. No "misses" case may have a blocked ray, no "blocked" case
// a free one; and each predicate must say yes often enough to matter.

#include <gtest/gtest.h>

#include <random>

#include "lvbrt/geometry/ray_offset.h"
#include "lvbrt/geometry/triangle.h"
#include "lvbrt/lvb/hit_rays.h"
#include "lvbrt/visibility/shadow_shaft.h"

namespace lvbrt {
namespace {

#ifdef NDEBUG
constexpr int kCases = 100000;
constexpr int kSamples = 64;
#else
constexpr int kCases = 2000;
constexpr int kSamples = 32;
#endif

using Corners = std::array<Vec3d, 3>;

struct Sampler {
  std::mt19937_64 rng;
  float unit() { return std::uniform_real_distribution<float>(0, 1)(rng); }
  float range(float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }
  Vec3f point(float s) { return {range(-s, s), range(-s, s), range(-s, s)}; }
  // Barycentrics (u, v) in the closed triangle, a fifth of them on an edge or a corner.
  std::pair<float, float> barycentric() {
    const int kind = int(rng() % 10);
    float u = unit(), v = unit();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    if (kind == 0) v = 0;
    if (kind == 1) u = 0;
    if (kind == 2) v = 1 - u;
    if (kind == 3) u = float(rng() % 2), v = u > 0 ? 0.0f : float(rng() % 2);
    return {u, v};
  }
};

// The renderer's shadow ray from barycentrics (u, v) of `t` toward `light`, if it is asked
// (hit from the light's side, light in front): hit_geometry's steps with the hit from that side.
std::optional<Ray> shadow_ray(const TriangleVertices& t, float u, float v, const Vec3f& light) {
  HitGeometry g;
  const float w = 1.0f - u - v;
  g.position = t.a * w + t.b * u + t.c * v;
  g.epsilon = ray_epsilon(g.position, t.a, t.b, t.c);
  Vec3f ng = normalize(cross(t.b - t.a, t.c - t.a));
  if (dot(ng, light - g.position) < 0) ng = -ng;
  g.geometric_normal = g.shading_normal = ng;
  const HitToLight s = toward_light(g, light);
  if (!s.faces_light) return std::nullopt;
  return s.ray;
}

bool blocks(const TriangleVertices& s, const Ray& r) {
  TriangleHit h;
  return intersect_watertight(WatertightRay(r), s, r.tmin, r.tmax, h);
}

// Barycentrics of the part `path` (child indices as ClassTable::lookup numbers them) mapped
// from the part's own barycentrics (u, v).
std::pair<float, float> to_parent(const std::vector<int>& path, float u, float v) {
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    switch (*it) {
      case 0: u = u / 2, v = v / 2; break;
      case 1: u = (u + 1) / 2, v = v / 2; break;
      case 2: u = u / 2, v = (v + 1) / 2; break;
      default: u = (1 - u) / 2, v = (1 - v) / 2; break;
    }
  }
  return {u, v};
}

Corners part_corners(const TriangleVertices& t, const std::vector<int>& path) {
  Corners p{Vec3d(t.a), Vec3d(t.b), Vec3d(t.c)};
  for (const int k : path) {
    const Vec3d m01 = (p[0] + p[1]) * 0.5, m12 = (p[1] + p[2]) * 0.5, m02 = (p[0] + p[2]) * 0.5;
    const Corners parts[4] = {{p[0], m01, m02}, {m01, p[1], m12}, {m02, m12, p[2]}, {m12, m02, m01}};
    p = parts[k];
  }
  return p;
}

// A candidate occluder for `t`: random between it and the light, a neighbour sharing an edge
// (coplanar, folded either way), or a large triangle across the shaft.
TriangleVertices occluder(Sampler& r, const TriangleVertices& t, const Vec3f& light, float size) {
  const int kind = int(r.rng() % 4);
  if (kind == 0) {
    const float f = r.unit();
    const Vec3f c = (t.a + t.b + t.c) * (1.0f / 3) * (1 - f) + light * f;
    return {c + r.point(size), c + r.point(size), c + r.point(size)};
  }
  if (kind == 1) {
    const Vec3f n = normalize(cross(t.b - t.a, t.c - t.a));
    const Vec3f away = t.a + t.b - t.c;  // the edge's mirror of c: coplanar
    const float fold = kind == 1 ? r.range(-0.5f, 0.5f) * size : 0;
    return {t.a, t.b, away + n * fold};
  }
  if (kind == 2) {
    const float f = r.range(0.2f, 0.8f);
    const Vec3f c = (t.a + t.b + t.c) * (1.0f / 3) * (1 - f) + light * f;
    const float big = size * 8;
    return {c + r.point(big), c + r.point(big), c + r.point(big)};
  }
  return {t.b, t.c, t.c + r.point(size)};  // sharing an edge, any direction
}

TEST(ShadowShaft, PredicatesAgreeWithTheRenderersRays) {
  Sampler r{std::mt19937_64(2026)};
  int misses = 0, blocked = 0, undecidable = 0, rays = 0;
  for (int i = 0; i < kCases; ++i) {
    const float scale = std::pow(10.0f, float(int(r.rng() % 4)) * 2 - 2);  // 1e-2 .. 1e4
    const Vec3f offset = r.point(3 * scale) * float(r.rng() % 2);
    const float size = scale * r.range(0.05f, 1.0f);
    const TriangleVertices t{offset + r.point(size), offset + r.point(size), offset + r.point(size)};
    const Vec3f light = offset + r.point(4 * scale);
    const TriangleVertices s = occluder(r, t, light, size);
    std::vector<int> path;
    const int depth = int(r.rng() % 4);
    for (int d = 0; d < depth; ++d) path.push_back(int(r.rng() % 4));
    const std::optional<ShadowShaft> w = make_shadow_shaft(t, part_corners(t, path), light);
    if (!w) {
      ++undecidable;
      continue;
    }
    const bool says_miss = shaft_misses(*w, s);
    const bool says_blocked = shaft_blocked_by(*w, s);
    ASSERT_FALSE(says_miss && says_blocked) << "case " << i;
    if (!says_miss && !says_blocked) continue;
    misses += says_miss;
    blocked += says_blocked;
    for (int k = 0; k < kSamples; ++k) {
      const auto [pu, pv] = r.barycentric();
      const auto [u, v] = to_parent(path, pu, pv);
      const std::optional<Ray> ray = shadow_ray(t, u, v, light);
      if (!ray) continue;
      ++rays;
      const bool hit = blocks(s, *ray);
      ASSERT_FALSE(says_miss && hit) << "case " << i << " sample " << k << ": a 'misses' occluder blocks";
      ASSERT_FALSE(says_blocked && !hit) << "case " << i << " sample " << k << ": a 'blocked' shaft has a free ray";
    }
  }
  // Each answer must be common enough to matter (a predicate that never says yes is safe too).
  EXPECT_GT(misses, kCases / 4);
  EXPECT_GT(blocked, kCases / 50);
  EXPECT_LT(undecidable, kCases / 10);
  EXPECT_GT(rays, kCases * kSamples / 8);
  std::printf("shaft predicates: %d misses, %d blocked, %d undecidable, %d rays checked\n", misses, blocked,
              undecidable, rays);
}

// Margin cases at the rays' start (issue 24), at coordinates near 1, 1e3 and 1e6: a small lit
// triangle with the light straight above and a parallel blocker over it. Each shadow ray
// starts epsilon above the surface and is tested from tmin = epsilon along its direction,
// about 2 epsilon up: a blocker at 1.8 epsilon lies between the offset origin and that first
// point, so no ray meets it and the shaft must not call the triangle blocked; at 2.1 epsilon
// every ray meets it, but within the margin the predicate keeps above the rays' first points
// (tmin plus 2^-18 of the coordinates), so it is left to a ray; at 4 epsilon every ray meets
// it and the shaft says so (the case is one the predicate can decide).
TEST(ShadowShaft, BlockerBetweenTheOffsetOriginAndTheRaysStart) {
  Sampler r{std::mt19937_64(24)};
  for (const float k : {1.0f, 1e3f, 1e6f}) {
    SCOPED_TRACE(k);
    const Vec3f o{k, k, k};
    const TriangleVertices t{o, o + Vec3f{0.01f * k, 0, 0}, o + Vec3f{0, 0, 0.01f * k}};
    const Vec3f light = o + Vec3f{0.005f * k, 2 * k, 0.005f * k};
    const float eps = ray_epsilon(t.a, t.a, t.b, t.c);  // the same for every point of t
    const std::optional<ShadowShaft> w = make_shadow_shaft(t, {Vec3d(t.a), Vec3d(t.b), Vec3d(t.c)}, light);
    ASSERT_TRUE(w);
    for (const float height : {1.8f, 2.1f, 4.0f}) {
      SCOPED_TRACE(height);
      const float y = k + height * eps;
      const TriangleVertices s{{o.x - 0.005f * k, y, o.z - 0.005f * k},
                               {o.x + 0.03f * k, y, o.z - 0.005f * k},
                               {o.x - 0.005f * k, y, o.z + 0.03f * k}};
      const bool below_start = height < 2;
      for (int i = 0; i < 200; ++i) {
        const auto [u, v] = r.barycentric();
        const std::optional<Ray> ray = shadow_ray(t, u, v, light);
        ASSERT_TRUE(ray);
        ASSERT_EQ(blocks(s, *ray), !below_start) << "sample " << i;
      }
      EXPECT_EQ(shaft_blocked_by(*w, s), height > 3) << "blocked only beyond the margin above the rays' start";
    }
  }
}

TEST(ShadowShaft, NeighboursOfAFlatMeshNeverBlockIt) {
  // A 4x4 grid of coplanar triangles lit from above: every neighbour (coplanar, sharing an
  // edge or a corner) must be separated, or no mesh triangle could ever be LIT.
  const Vec3f light{0.3f, 5, 0.2f};
  std::vector<TriangleVertices> grid;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const Vec3f p{float(i), 0, float(j)};
      grid.push_back({p, p + Vec3f{1, 0, 0}, p + Vec3f{0, 0, 1}});
      grid.push_back({p + Vec3f{1, 0, 0}, p + Vec3f{1, 0, 1}, p + Vec3f{0, 0, 1}});
    }
  for (const TriangleVertices& t : grid) {
    const std::optional<ShadowShaft> w = make_shadow_shaft(t, {Vec3d(t.a), Vec3d(t.b), Vec3d(t.c)}, light);
    ASSERT_TRUE(w);
    for (const TriangleVertices& s : grid) EXPECT_TRUE(shaft_misses(*w, s));
  }
}

TEST(ShadowShaft, SupportBothEqualsTheTwoSupports) {
  Sampler r{std::mt19937_64(7)};
  for (int i = 0; i < 1000; ++i) {
    const TriangleVertices t{r.point(1), r.point(1), r.point(1)};
    const std::optional<ShadowShaft> w = make_shadow_shaft(t, {Vec3d(t.a), Vec3d(t.b), Vec3d(t.c)}, r.point(4));
    if (!w) continue;
    const Vec3d m(r.point(1));
    const auto [up, down] = w->support_both(m);
    EXPECT_DOUBLE_EQ(up, w->support(m));
    EXPECT_DOUBLE_EQ(down, w->support(-m));
  }
}

TEST(ShadowShaft, LightInThePlaneIsNeverDecided) {
  const TriangleVertices t{{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  EXPECT_FALSE(make_shadow_shaft(t, {Vec3d(t.a), Vec3d(t.b), Vec3d(t.c)}, Vec3f{3, 0, 3}));
  EXPECT_FALSE(make_shadow_shaft(t, {Vec3d(t.a), Vec3d(t.b), Vec3d(t.c)}, Vec3f{3, 1e-7f, 3}));
  EXPECT_TRUE(make_shadow_shaft(t, {Vec3d(t.a), Vec3d(t.b), Vec3d(t.c)}, Vec3f{3, 1, 3}));
}

}  // namespace
}  // namespace lvbrt
