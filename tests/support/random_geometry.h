#pragma once
// Seeded random triangle soups and rays for the kd-tree tests (the same on every machine for
// a given seed, as std::mt19937_64 is specified exactly).

#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "lvbrt/geometry/ray.h"
#include "lvbrt/geometry/triangle.h"

namespace lvbrt::testing {

struct Rng {
  std::mt19937_64 gen;
  explicit Rng(std::uint64_t seed) : gen(seed) {}
  float uniform(float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(gen); }
  Vec3f point(float lo, float hi) { return {uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)}; }
};

/// `n` triangles with corners within `size` of a centre in [-1, 1]^3.
inline std::vector<TriangleVertices> random_soup(std::size_t n, std::uint64_t seed, float size = 0.2f) {
  Rng rng(seed);
  std::vector<TriangleVertices> tris;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3f c = rng.point(-1, 1);
    tris.push_back({c + rng.point(-size, size), c + rng.point(-size, size), c + rng.point(-size, size)});
  }
  return tris;
}

/// Rays between two points of [-1.5, 1.5]^3: half of them segments (tmax 1), half unbounded.
inline std::vector<Ray> random_rays(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Ray> rays(n);
  for (Ray& r : rays) {
    r.org = rng.point(-1.5f, 1.5f);
    r.dir = rng.point(-1.5f, 1.5f) - r.org;
    r.tmin = 0;
    r.tmax = rng.uniform(0, 1) < 0.5f ? 1.0f : std::numeric_limits<float>::infinity();
  }
  return rays;
}

}  // namespace lvbrt::testing
