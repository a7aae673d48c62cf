#pragma once
// The LVB invariant checked with the renderer's shadow rays and exact arithmetic: for every
// (leaf, light) whose bit is 0, no triangle of another leaf meets a shadow ray the renderer
// would trace from a point of the leaf's triangles. The rays are the renderer's own
// (lvb/hit_rays.h, toward_light: ray_epsilon, the origin offset to the light's side, tmin =
// epsilon, tmax 1e-5 of the distance short of the light) and judged by tests/support/exact_ray.h,
// with no slack at either end of the segment: the scale at which the bits' margin matters. The
// render tests (tests/render/lvb_render_test.cpp) check the same on the rays the renderer
// actually traced.

#include <algorithm>
#include <array>
#include <optional>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "lvbrt/accel/clip.h"
#include "lvbrt/accel/kdtree.h"
#include "lvbrt/geometry/ray_offset.h"
#include "lvbrt/lvb/hit_rays.h"
#include "lvbrt/lvb/lvb_table.h"
#include "support/exact_ray.h"

namespace lvbrt::testing {

/// The shadow ray the renderer traces from `p` on the flat triangle `tri` to `light`, seen
/// from the light's side (toward_light on the hit's geometry), or none when the light is in
/// the triangle's plane (the renderer counts that as facing away).
inline std::optional<Ray> renderer_shadow_ray(const Vec3f& p, const TriangleVertices& tri, const Vec3d& light) {
  const Vec3f lp(light);
  HitGeometry g;
  g.position = p;
  g.epsilon = ray_epsilon(p, tri.a, tri.b, tri.c);
  g.geometric_normal = normalize(cross(tri.b - tri.a, tri.c - tri.a));
  if (dot(g.geometric_normal, lp - p) < 0) g.geometric_normal = -g.geometric_normal;  // a hit from the lit side
  g.shading_normal = g.geometric_normal;
  const HitToLight test = toward_light(g, lp);
  if (!test.faces_light) return std::nullopt;
  return test.ray;
}

struct CulledPairCheck {
  std::size_t culled_pairs = 0, rays = 0, failures = 0;
  std::vector<std::string> examples;  ///< the first few failures
  std::string report() const {
    std::string out;
    for (const std::string& e : examples) out += e + "\n";
    return out;
  }
};

/// Checks every culled (leaf, light) of `table` from points of the leaf's triangles clipped to
/// its cell: the clipped polygon's corners, its edges' midpoints and `interior` random points.
inline CulledPairCheck check_culled_pairs(const KdTree& tree, std::span<const Vec3d> lights, const LvbTable& table,
                                          std::mt19937_64& rng, int interior = 3) {
  CulledPairCheck out;
  const auto& tris = tree.triangles();
  std::uniform_real_distribution<double> u(0, 1);
  for (std::uint32_t id = 0; id < tree.leaves().size(); ++id) {
    const KdLeaf& leaf = tree.leaves()[id];
    if (leaf.count == 0) continue;
    const std::span<const std::uint32_t> own = tree.leaf_triangles(id);
    for (std::size_t l = 0; l < lights.size(); ++l) {
      if (table.bit(id, l)) continue;
      ++out.culled_pairs;
      for (const std::uint32_t t : own) {
        std::array<Vec3d, 9> poly;
        const std::size_t m = clip_triangle(tris[t], Aabbd{Vec3d(leaf.cell.lo), Vec3d(leaf.cell.hi)}, poly);
        std::vector<Vec3d> points(poly.begin(), poly.begin() + static_cast<std::ptrdiff_t>(m));
        for (std::size_t k = 0; k < m; ++k) points.push_back((poly[k] + poly[(k + 1) % m]) * 0.5);
        for (int s = 0; s < interior && m >= 3; ++s) {
          const double a = u(rng), b = u(rng) * (1 - a);
          points.push_back(poly[0] * (1 - a - b) + poly[1 + s % (m - 2)] * a + poly[2 + s % (m - 2)] * b);
        }
        for (const Vec3d& x : points) {
          const std::optional<Ray> ray = renderer_shadow_ray(Vec3f(x), tris[t], lights[l]);
          if (!ray) continue;
          ++out.rays;
          for (const ExactHit& h : exact_all_hits(*ray, tris)) {
            if (std::find(own.begin(), own.end(), h.triangle) != own.end()) continue;  // exact mode's job
            if (++out.failures > 5) continue;
            std::ostringstream os;
            os << "leaf " << id << " light " << l << " culled, but triangle " << h.triangle
               << " blocks the shadow ray from triangle " << t << " at (" << x.x << ", " << x.y << ", " << x.z
               << "), t = " << h.t << " of [" << ray->tmin << ", " << ray->tmax << "]";
            out.examples.push_back(os.str());
          }
        }
      }
    }
  }
  return out;
}

}  // namespace lvbrt::testing
