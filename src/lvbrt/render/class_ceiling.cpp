#include "lvbrt/render/class_ceiling.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <stdexcept>

#include "lvbrt/lvb/hit_rays.h"
#include "lvbrt/visibility/triangle_classes.h"

namespace lvbrt {
namespace {

using UvCorners = std::array<std::array<double, 2>, 3>;

// A part at the depth limit: its triangle, light and path (two bits per level, root first).
struct PartKey {
  std::uint32_t triangle, light;
  std::uint64_t path;
  friend auto operator<=>(const PartKey&, const PartKey&) = default;
};

PartKey key_of(const ShadowQuery& q, int depth) {
  double u = q.u, v = q.v;
  std::uint64_t path = 0;
  for (int d = 0; d < depth; ++d) path = path << 2 | std::uint64_t(descend_to_child(u, v));
  return {q.triangle, q.light, path};
}

UvCorners corners_of(const PartKey& key, int depth) {
  UvCorners c{{{0, 0}, {1, 0}, {0, 1}}};
  for (int d = depth - 1; d >= 0; --d) c = child_corners(c, int(key.path >> (2 * d) & 3));
  return c;
}

enum class Uniformity : std::uint8_t { kLit, kShadowed, kMixed };

// Samples the part on a triangular grid with the renderer's hit geometry and shadow rays.
Uniformity sample_part(const Scene& scene, const KdTree& tree, const PartKey& key, int depth, int grid,
                       std::uint64_t& rays) {
  const UvCorners c = corners_of(key, depth);
  const Triangle& tri = scene.triangles[key.triangle];
  const Vec3f light = Vec3f(scene.lights[key.light].position);
  const Vec3f centre = (scene.positions[tri.v[0]] + scene.positions[tri.v[1]] + scene.positions[tri.v[2]]) / 3.0f;
  // Arriving from the light's side, as the test's camera ray did (its hit faced the light).
  Ray incoming;
  incoming.org = light;
  incoming.dir = centre - light;
  bool lit = false, shadowed = false;
  for (int i = 0; i <= grid; ++i)
    for (int j = 0; i + j <= grid; ++j) {
      const double s = double(i) / grid, t = double(j) / grid;
      RayHit hit;
      hit.triangle = key.triangle;
      hit.u = float(c[0][0] + s * (c[1][0] - c[0][0]) + t * (c[2][0] - c[0][0]));
      hit.v = float(c[0][1] + s * (c[1][1] - c[0][1]) + t * (c[2][1] - c[0][1]));
      const HitToLight h = toward_light(hit_geometry(scene, incoming, hit), light);
      if (!h.faces_light) continue;
      ++rays;
      (tree.occluded(h.ray) ? shadowed : lit) = true;
      if (lit && shadowed) return Uniformity::kMixed;
    }
  return shadowed ? Uniformity::kShadowed : lit ? Uniformity::kLit : Uniformity::kMixed;
}

}  // namespace

std::vector<CeilingCounts> measure_class_ceiling(const Scene& scene, const KdTree& tree,
                                                 std::span<const ShadowTest> tests, const CeilingOptions& options) {
  if (options.depth < 0 || options.depth > 31) throw std::invalid_argument("ceiling depth must be in [0, 31]");
  if (options.grid < 1) throw std::invalid_argument("ceiling grid must be at least 1");
  std::vector<PartKey> keys(tests.size());
  tbb::parallel_for(std::size_t{0}, tests.size(), [&](std::size_t i) { keys[i] = key_of(tests[i].query, options.depth); });
  std::vector<PartKey> parts = keys;
  tbb::parallel_sort(parts.begin(), parts.end());
  parts.erase(std::unique(parts.begin(), parts.end()), parts.end());
  std::vector<Uniformity> uniform(parts.size());
  std::vector<std::uint64_t> rays(parts.size());
  tbb::parallel_for(std::size_t{0}, parts.size(), [&](std::size_t i) {
    uniform[i] = sample_part(scene, tree, parts[i], options.depth, options.grid, rays[i]);
  });
  std::vector<CeilingCounts> out(scene.lights.size());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    ++out[parts[i].light].parts;
    out[parts[i].light].rays += rays[i];
  }
  for (const PartKey& k : keys) {
    CeilingCounts& c = out[k.light];
    ++c.tests;
    const auto at = std::lower_bound(parts.begin(), parts.end(), k);
    const Uniformity u = uniform[std::size_t(at - parts.begin())];
    c.uniform_lit += u == Uniformity::kLit;
    c.uniform_shadowed += u == Uniformity::kShadowed;
  }
  return out;
}

}  // namespace lvbrt
