// The packet traversal and the batch queries must give every ray exactly the result of the
// single-ray traversal: same t, u, v bits, triangle, confirming leaf and any-hit answer.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <random>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/accel/kdtree_packet.h"

#include "support/random_geometry.h"

namespace lvbrt {
namespace {

using kd_detail::kPacketWidth;

using testing::random_rays;
using testing::random_soup;
using testing::Rng;

// A flat grid of n x n squares (two triangles each) in the plane z = 0: shared edges and
// vertices, every triangle in one plane.
std::vector<TriangleVertices> flat_grid(int n) {
  std::vector<TriangleVertices> tris;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec3f a{float(i), float(j), 0}, b{float(i + 1), float(j), 0}, c{float(i + 1), float(j + 1), 0},
          d{float(i), float(j + 1), 0};
      tris.push_back({a, b, c});
      tris.push_back({a, c, d});
    }
  return tris;
}

// Axis-aligned boxes (12 triangles each) on a lattice: faces in split planes, coplanar faces of
// neighbours.
std::vector<TriangleVertices> box_lattice(int n) {
  std::vector<TriangleVertices> tris;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec3f lo{float(i), float(j), 0}, hi{float(i) + 0.5f, float(j) + 0.5f, float((i + j) % 3) * 0.5f + 0.5f};
      const auto corner = [&](int m) { return Vec3f{m & 1 ? hi.x : lo.x, m & 2 ? hi.y : lo.y, m & 4 ? hi.z : lo.z}; };
      const int faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
      for (const auto& f : faces) {
        tris.push_back({corner(f[0]), corner(f[1]), corner(f[2])});
        tris.push_back({corner(f[0]), corner(f[2]), corner(f[3])});
      }
    }
  return tris;
}

bool same_hit(const RayHit& a, const RayHit& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Compares the batch queries and packets formed from every run of kPacketWidth rays (and from
// a shuffled order, which mixes unrelated rays in one packet) with the single-ray queries.
void expect_same_as_single(const KdTree& tree, std::span<const Ray> rays, std::uint64_t seed) {
  std::vector<RayHit> single(rays.size());
  std::vector<std::uint8_t> single_blocked(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    single[i] = tree.intersect(rays[i]);
    single_blocked[i] = tree.occluded(rays[i]) ? 1 : 0;
  }
  std::vector<RayHit> batch(rays.size());
  std::vector<std::uint8_t> batch_blocked(rays.size());
  tree.intersect(rays, batch);
  tree.occluded(rays, batch_blocked);
  std::vector<RayHit> serial(rays.size());
  std::vector<std::uint8_t> serial_blocked(rays.size());
  tree.intersect_serial(rays, serial);
  tree.occluded_serial(rays, serial_blocked);

  std::vector<std::size_t> order(rays.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::vector<RayHit> packed(rays.size()), shuffled(rays.size());
  std::vector<std::uint8_t> packed_blocked(rays.size()), shuffled_blocked(rays.size());
  const auto run_packets = [&](std::span<RayHit> hits, std::span<std::uint8_t> blocked) {
    for (std::size_t g = 0; g < order.size(); g += kPacketWidth) {
      const std::size_t n = std::min<std::size_t>(kPacketWidth, order.size() - g);
      std::vector<const Ray*> group;
      std::vector<RayHit*> out;
      std::vector<std::uint8_t*> out_blocked;
      for (std::size_t j = 0; j < n; ++j) {
        group.push_back(&rays[order[g + j]]);
        out.push_back(&hits[order[g + j]]);
        out_blocked.push_back(&blocked[order[g + j]]);
      }
      kd_detail::intersect_packet(tree, group, out);
      kd_detail::occluded_packet(tree, group, out_blocked);
    }
  };
  run_packets(packed, packed_blocked);
  std::shuffle(order.begin(), order.end(), std::mt19937_64(seed));
  run_packets(shuffled, shuffled_blocked);

  std::size_t hits = 0, blocked = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    hits += single[i].hit();
    blocked += single_blocked[i];
    ASSERT_TRUE(same_hit(single[i], batch[i])) << "batch, ray " << i;
    ASSERT_TRUE(same_hit(single[i], serial[i])) << "serial batch, ray " << i;
    ASSERT_TRUE(same_hit(single[i], packed[i])) << "packet, ray " << i;
    ASSERT_TRUE(same_hit(single[i], shuffled[i])) << "shuffled packet, ray " << i;
    ASSERT_EQ(single_blocked[i], batch_blocked[i]) << "batch, ray " << i;
    ASSERT_EQ(single_blocked[i], serial_blocked[i]) << "serial batch, ray " << i;
    ASSERT_EQ(single_blocked[i], packed_blocked[i]) << "packet, ray " << i;
    ASSERT_EQ(single_blocked[i], shuffled_blocked[i]) << "shuffled packet, ray " << i;
  }
  // The workloads must exercise both outcomes.
  EXPECT_GT(hits, 0u);
  EXPECT_LT(hits, rays.size());
  EXPECT_GT(blocked, 0u);
}

// Coherent rays from one eye through a grid of points (camera-like, image order).
std::vector<Ray> pinhole_rays(const Vec3f& eye, const Vec3f& lo, const Vec3f& hi, int n) {
  std::vector<Ray> rays;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec3f target{lo.x + (hi.x - lo.x) * (i + 0.5f) / n, lo.y + (hi.y - lo.y) * (j + 0.5f) / n, lo.z + (hi.z - lo.z) * 0.5f};
      Ray r;
      r.org = eye;
      r.dir = target - eye;
      rays.push_back(r);
    }
  return rays;
}

// Shadow-like rays: from the single-ray hits of `primary` to each light, ends excluded.
std::vector<Ray> shadow_rays_of(const KdTree& tree, std::span<const Ray> primary, std::span<const Vec3f> lights) {
  std::vector<Ray> rays;
  for (const Ray& p : primary) {
    const RayHit h = tree.intersect(p);
    if (!h.hit()) continue;
    for (const Vec3f& light : lights) {
      Ray s;
      s.org = p.org + p.dir * h.t;
      s.dir = light - s.org;
      s.tmin = 1e-4f;
      s.tmax = 1.0f - 1e-4f;
      rays.push_back(s);
    }
  }
  return rays;
}

TEST(KdTreePacket, RandomSoupCameraShadowAndRandomRays) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const KdTree tree = KdTree::build(random_soup(3000, seed, 0.15f));
    const std::vector<Ray> camera = pinhole_rays({0.1f, -0.2f, -3.0f}, {-1.2f, -1.2f, 0}, {1.2f, 1.2f, 0}, 64);
    expect_same_as_single(tree, camera, seed);
    const Vec3f lights[] = {{2.0f, 2.5f, -2.0f}, {-0.3f, 0.2f, 0.1f}};
    expect_same_as_single(tree, shadow_rays_of(tree, camera, lights), seed);
    expect_same_as_single(tree, random_rays(4000, seed), seed);
  }
}

TEST(KdTreePacket, CoplanarGridThroughEdgesAndVertices) {
  const KdTree tree = KdTree::build(flat_grid(16));
  std::vector<Ray> rays;
  // Through every vertex, every edge midpoint and cell centre, from above, slanted and straight
  // down (dir with exact zeros), plus rays in the plane itself.
  for (int i = 0; i <= 32; ++i)
    for (int j = 0; j <= 32; ++j) {
      const Vec3f p{i * 0.5f, j * 0.5f, 0};
      for (const Vec3f& eye : {Vec3f{p.x, p.y, 3}, Vec3f{-1, -2, 5}, Vec3f{p.x + 0.5f, p.y, 1}}) {
        Ray r;
        r.org = eye;
        r.dir = p - eye;
        r.tmax = 2.0f;
        rays.push_back(r);
      }
      Ray in_plane;
      in_plane.org = {-1, p.y, 0};
      in_plane.dir = {1, 0, 0};
      rays.push_back(in_plane);
    }
  expect_same_as_single(tree, rays, 7);
}

TEST(KdTreePacket, AxisAlignedBoxesAndRaysStartingOnLeafBoundaries) {
  const KdTree tree = KdTree::build(box_lattice(6));
  Rng rng(11);
  std::vector<Ray> rays;
  // Origins exactly at leaf cell corners and on split planes, axis-aligned and general
  // directions, tmin on and off zero.
  for (const KdLeaf& leaf : tree.leaves()) {
    for (int m = 0; m < 8; ++m) {
      Ray r;
      r.org = {m & 1 ? leaf.cell.hi.x : leaf.cell.lo.x, m & 2 ? leaf.cell.hi.y : leaf.cell.lo.y,
               m & 4 ? leaf.cell.hi.z : leaf.cell.lo.z};
      if (!std::isfinite(r.org.x) || !std::isfinite(r.org.y) || !std::isfinite(r.org.z)) continue;
      const int axis = m % 3;
      r.dir = {0, 0, 0};
      r.dir[axis] = (m & 4) ? -1.0f : 1.0f;
      if (m >= 6) r.dir = rng.point(-1, 1);
      r.tmin = (m & 1) ? 1e-4f : 0.0f;
      rays.push_back(r);
    }
    if (rays.size() > 6000) break;
  }
  const std::vector<Ray> camera = pinhole_rays({-2.0f, -2.0f, 4.0f}, {0, 0, 0}, {6, 6, 0}, 48);
  rays.insert(rays.end(), camera.begin(), camera.end());
  const Vec3f lights[] = {{3.0f, 3.0f, 3.0f}, {0.25f, 0.25f, 2.0f}};
  const std::vector<Ray> shadow = shadow_rays_of(tree, camera, lights);
  rays.insert(rays.end(), shadow.begin(), shadow.end());
  expect_same_as_single(tree, rays, 13);
}

// Degenerate and extreme rays, several of each kind in a row so that the batch queries put
// them in one packet: zero, tiny and huge directions, NaN and infinite components, empty and
// inverted intervals, origins far outside. The packet setup (root clip, watertight shear,
// direction bins) must treat them exactly as the single-ray query does.
TEST(KdTreePacket, DegenerateRaysInPackets) {
  const KdTree tree = KdTree::build(random_soup(2000, 17, 0.2f));
  Rng rng(23);
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Ray> rays;
  const auto add_kind = [&](auto&& make) {
    for (int i = 0; i < 12; ++i) rays.push_back(make());
  };
  const auto near_ray = [&](float dir_scale) {
    Ray r;
    r.org = rng.point(-0.1f, 0.1f) + Vec3f{0, 0, -2};
    r.dir = (Vec3f{0.1f, 0.2f, 1.0f} + rng.point(-0.01f, 0.01f)) * dir_scale;
    return r;
  };
  add_kind([&] { return near_ray(1.0f); });
  add_kind([&] { return near_ray(1e-30f); });
  add_kind([&] { return near_ray(1e-38f); });  // subnormal-sized components
  add_kind([&] { return near_ray(1e30f); });
  add_kind([&] {
    Ray r = near_ray(1.0f);
    r.dir = {0, 0, 0};
    return r;
  });
  add_kind([&] {
    Ray r = near_ray(1.0f);
    r.dir.x = 0;  // parallel to x planes
    r.dir.y = 0;
    return r;
  });
  add_kind([&] {
    Ray r = near_ray(1.0f);
    r.dir.y = nan;
    return r;
  });
  add_kind([&] {
    Ray r = near_ray(1.0f);
    r.dir.z = inf;
    return r;
  });
  add_kind([&] {
    Ray r = near_ray(1.0f);
    r.org.x = nan;
    return r;
  });
  add_kind([&] {
    Ray r = near_ray(1.0f);
    r.tmin = 2.5f, r.tmax = 1.0f;  // inverted interval
    return r;
  });
  add_kind([&] {
    Ray r = near_ray(1.0f);
    r.tmin = r.tmax = 2.0f;  // a single point
    return r;
  });
  add_kind([&] {
    Ray r = near_ray(1.0f);
    r.org = r.org * 1e6f;  // far outside, pointing past the scene
    return r;
  });
  add_kind([&] {
    Ray r = near_ray(-1.0f);
    r.org = {0, 0, 2};
    r.tmax = inf;
    return r;
  });
  expect_same_as_single(tree, rays, 29);
}

TEST(KdTreePacket, PartialPacketsAndEmptyTree) {
  const KdTree tree = KdTree::build(random_soup(500, 5, 0.2f));
  const std::vector<Ray> camera = pinhole_rays({0, 0, -3}, {-1, -1, 0}, {1, 1, 0}, 5);  // 25 rays: a 1-ray tail
  expect_same_as_single(tree, camera, 3);

  const KdTree empty = KdTree::build({});
  std::vector<RayHit> hits(camera.size());
  std::vector<std::uint8_t> blocked(camera.size(), 1);
  empty.intersect(camera, hits);
  empty.occluded(camera, blocked);
  for (std::size_t i = 0; i < camera.size(); ++i) {
    EXPECT_FALSE(hits[i].hit());
    EXPECT_EQ(blocked[i], 0);
  }
}

}  // namespace
}  // namespace lvbrt
