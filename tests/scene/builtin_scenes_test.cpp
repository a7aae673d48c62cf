#include "lvbrt/scene/builtin_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "lvbrt/base/error.h"
#include "lvbrt/geometry/aabb.h"

namespace lvbrt {
namespace {

// Golden values observed when the scenes were written: any change to the generators shows
// up here. Update them only for an intended change of the scenes.
constexpr std::uint64_t kCityTriangles = 45888;
constexpr double kCityCoordinateSum = 492564.44743878918;
constexpr double kCitySquaredSum = 230417249.32123673;
constexpr std::size_t kCityClosedParts = 3072;  // every box; all but the sphere
constexpr std::uint64_t kCornellTriangles = 4450;
constexpr double kCornellCoordinateSum = 1468533.7019779151;
constexpr double kCornellSquaredSum = 385204242.6487754;

const SceneDescription& city() {
  static const SceneDescription scene = make_builtin_scene("city");
  return scene;
}
const SceneDescription& cornell() {
  static const SceneDescription scene = make_builtin_scene("cornell");
  return scene;
}

// The plain sum misses symmetric changes (a box grown on both sides); the sum of squares
// catches those.
double coordinate_sum(const SceneDescription& scene) {
  double sum = 0;
  for (const MeshSource& m : scene.meshes)
    for (const Vec3d& p : m.positions) sum += p.x + p.y + p.z;
  return sum;
}
double squared_sum(const SceneDescription& scene) {
  double sum = 0;
  for (const MeshSource& m : scene.meshes)
    for (const Vec3d& p : m.positions) sum += dot(p, p);
  return sum;
}

Aabbd bounds(const SceneDescription& scene) {
  Aabbd box;
  for (const MeshSource& m : scene.meshes)
    for (const MeshTriangle& t : m.triangles)
      for (std::uint32_t v : t.v) box.extend(m.positions[v]);
  return box;
}

/// A set of triangles of one mesh connected through shared vertex indices.
struct Part {
  std::vector<std::size_t> triangles;
  bool closed = false;  ///< every directed edge is matched by its reverse exactly once
  double volume = 0;    ///< signed: positive when wound counter-clockwise seen from outside
  Aabbd box;
};

std::vector<Part> parts_of(const MeshSource& m) {
  std::vector<std::uint32_t> root(m.positions.size());
  std::iota(root.begin(), root.end(), 0u);
  const auto find = [&](std::uint32_t v) {
    while (root[v] != v) v = root[v] = root[root[v]];
    return v;
  };
  for (const MeshTriangle& t : m.triangles) {
    root[find(t.v[1])] = find(t.v[0]);
    root[find(t.v[2])] = find(t.v[0]);
  }
  std::map<std::uint32_t, Part> by_root;
  for (std::size_t i = 0; i < m.triangles.size(); ++i)
    by_root[find(m.triangles[i].v[0])].triangles.push_back(i);
  std::vector<Part> parts;
  for (auto& [r, part] : by_root) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    for (std::size_t i : part.triangles) {
      const auto& v = m.triangles[i].v;
      const Vec3d &a = m.positions[v[0]], &b = m.positions[v[1]], &c = m.positions[v[2]];
      part.volume += dot(a, cross(b, c)) / 6;
      for (int k = 0; k < 3; ++k) {
        ++edges[{v[k], v[(k + 1) % 3]}];
        part.box.extend(m.positions[v[k]]);
      }
    }
    part.closed = true;
    for (const auto& [e, n] : edges)
      if (n != 1 || edges.count({e.second, e.first}) == 0 || edges.at({e.second, e.first}) != 1)
        part.closed = false;
    parts.push_back(std::move(part));
  }
  return parts;
}

/// Pixel coordinates of p through the pinhole camera, or false if behind the near plane.
bool project(const Camera& cam, const Vec3d& p, double& px, double& py) {
  const Vec3d w = normalize(cam.at - cam.from);
  const Vec3d u = normalize(cross(w, cam.up));
  const Vec3d v = cross(u, w);
  const Vec3d d = p - cam.from;
  const double depth = dot(d, w);
  if (depth <= cam.hither) return false;
  const double t = std::tan(cam.fov_y_deg * std::numbers::pi / 360);
  const double aspect = static_cast<double>(cam.width) / cam.height;
  px = (dot(d, u) / depth / (t * aspect) + 1) / 2 * cam.width;
  py = (1 - dot(d, v) / depth / t) / 2 * cam.height;
  return true;
}

bool in_image(const Camera& cam, const Vec3d& p) {
  double x = 0, y = 0;
  return project(cam, p, x, y) && x >= 0 && x <= cam.width && y >= 0 && y <= cam.height;
}

void expect_same(const SceneDescription& a, const SceneDescription& b) {
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.camera, b.camera);
  EXPECT_EQ(a.background, b.background);
  EXPECT_EQ(a.ambient, b.ambient);
  EXPECT_EQ(a.materials, b.materials);
  ASSERT_EQ(a.lights.size(), b.lights.size());
  for (std::size_t i = 0; i < a.lights.size(); ++i) EXPECT_EQ(a.lights[i].light, b.lights[i].light);
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (std::size_t i = 0; i < a.meshes.size(); ++i) {
    const MeshSource &ma = a.meshes[i], &mb = b.meshes[i];
    EXPECT_EQ(ma.material, mb.material) << "mesh " << i;
    EXPECT_EQ(ma.positions, mb.positions) << "mesh " << i;
    EXPECT_EQ(ma.normals, mb.normals) << "mesh " << i;
    ASSERT_EQ(ma.triangles.size(), mb.triangles.size()) << "mesh " << i;
    for (std::size_t t = 0; t < ma.triangles.size(); ++t) {
      EXPECT_EQ(ma.triangles[t].v, mb.triangles[t].v);
      EXPECT_EQ(ma.triangles[t].n, mb.triangles[t].n);
      EXPECT_EQ(ma.triangles[t].t, mb.triangles[t].t);
    }
  }
}

/// Structural checks common to every builtin scene.
void expect_well_formed(const SceneDescription& s, const std::string& name) {
  EXPECT_EQ(s.source, "builtin:" + name);
  EXPECT_TRUE(s.has_view);
  EXPECT_EQ(s.stats.triangles_in_files, s.triangle_count());
  EXPECT_EQ(s.stats.zero_area_dropped, 0u);
  EXPECT_FALSE(s.meshes.empty());
  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    const MeshSource& m = s.meshes[i];
    SCOPED_TRACE("mesh " + std::to_string(i));
    EXPECT_EQ(m.node, kNoIndex);
    EXPECT_EQ(m.loc.file, "builtin:" + name);
    EXPECT_LT(m.material, s.materials.size());
    EXPECT_FALSE(m.triangles.empty());
    for (const Vec3d& p : m.positions) ASSERT_TRUE(is_finite(p));
    for (const Vec3d& n : m.normals) ASSERT_TRUE(is_finite(n));
    for (const MeshTriangle& t : m.triangles) {
      for (int k = 0; k < 3; ++k) {
        ASSERT_LT(t.v[k], m.positions.size());
        ASSERT_TRUE(t.n[k] == kNoIndex || t.n[k] < m.normals.size());
        ASSERT_TRUE(t.t[k] == kNoIndex || t.t[k] < m.uvs.size());
      }
      ASSERT_FALSE(is_zero_area(m.positions[t.v[0]], m.positions[t.v[1]], m.positions[t.v[2]]));
    }
  }
  const Camera& cam = s.camera;
  EXPECT_GT(cam.width, 0);
  EXPECT_GT(cam.height, 0);
  EXPECT_GT(cam.hither, 0);
  EXPECT_LT(cam.hither, length(bounds(s).extent()) * 1e-2);
  EXPECT_TRUE(in_image(cam, bounds(s).center()));
}

/// Closed parts (boxes) must have positive volume, open parts (Cornell walls) must face the
/// scene's centre, and meshes with normals (spheres) must enclose positive volume. Returns
/// the number of closed parts. Every light must lie outside every part's bounding box.
std::size_t expect_outward(const SceneDescription& s) {
  std::size_t closed = 0;
  const Vec3d centre = bounds(s).center();
  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    const MeshSource& m = s.meshes[i];
    SCOPED_TRACE("mesh " + std::to_string(i));
    if (!m.normals.empty()) {  // tessellated sphere: seams keep it from being index-closed
      double volume = 0;
      Aabbd box;
      for (const MeshTriangle& t : m.triangles) {
        const Vec3d &a = m.positions[t.v[0]], &b = m.positions[t.v[1]], &c = m.positions[t.v[2]];
        volume += dot(a, cross(b, c)) / 6;
        box.extend(a), box.extend(b), box.extend(c);
      }
      const double r = box.extent().x / 2;
      EXPECT_NEAR(volume, 4 * std::numbers::pi * r * r * r / 3, 0.1 * r * r * r);
      for (const auto& l : s.lights) EXPECT_FALSE(box.contains(l.light.position));
      continue;
    }
    for (const Part& part : parts_of(m)) {
      if (part.closed) {
        ++closed;
        EXPECT_GT(part.volume, 0);
        EXPECT_EQ(part.triangles.size(), 12u);  // all closed parts are boxes
        for (const auto& l : s.lights) EXPECT_FALSE(part.box.contains(l.light.position));
        continue;
      }
      for (std::size_t ti : part.triangles) {
        const auto& v = m.triangles[ti].v;
        const Vec3d &a = m.positions[v[0]], &b = m.positions[v[1]], &c = m.positions[v[2]];
        EXPECT_GT(dot(cross(b - a, c - a), centre - (a + b + c) / 3.0), 0);
      }
    }
  }
  return closed;
}

TEST(BuiltinScenes, NamesAreCityAndCornell) {
  EXPECT_EQ(builtin_scene_names(), (std::vector<std::string>{"city", "cornell"}));
  for (const std::string& name : builtin_scene_names())
    EXPECT_EQ(make_builtin_scene(name).source, "builtin:" + name);
}

TEST(BuiltinScenes, UnknownNameThrowsWithKnownNames) {
  try {
    make_builtin_scene("town");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "unknown builtin scene 'town' (known: city, cornell)");
  }
  EXPECT_THROW(make_builtin_scene(""), InputError);
  EXPECT_THROW(make_builtin_scene("builtin:city"), InputError);
}

TEST(BuiltinCity, SizeAndLights) {
  const SceneDescription& s = city();
  EXPECT_EQ(s.triangle_count(), kCityTriangles);
  ASSERT_EQ(s.lights.size(), 6u);
  for (const auto& l : s.lights) EXPECT_GT(l.light.position.y, 0) << "below the ground";
  EXPECT_EQ(s.camera.width, 1920);
  EXPECT_EQ(s.camera.height, 1080);
  EXPECT_EQ(s.materials.size(), 13u);
  EXPECT_EQ(s.meshes.size(), 221u);
  bool glass = false;
  for (const Material& m : s.materials) glass = glass || (m.transmittance > 0 && m.ior > 1);
  EXPECT_TRUE(glass);
}

TEST(BuiltinCity, WellFormed) { expect_well_formed(city(), "city"); }

TEST(BuiltinCity, BoxesWoundOutwardAndLightsOutside) {
  EXPECT_EQ(expect_outward(city()), kCityClosedParts);
}

TEST(BuiltinCity, WholeCityIsInView) {
  // Everything above the ground plane (buildings, robots, lamps) projects into the image.
  const SceneDescription& s = city();
  for (const MeshSource& m : s.meshes)
    for (const Vec3d& p : m.positions) {
      if (p.y > 0) {
        ASSERT_TRUE(in_image(s.camera, p)) << p.x << " " << p.y << " " << p.z;
      }
    }
}

TEST(BuiltinCity, DeterministicAndGolden) {
  expect_same(make_builtin_scene("city"), city());
  EXPECT_EQ(city().triangle_count(), kCityTriangles);
  EXPECT_NEAR(coordinate_sum(city()), kCityCoordinateSum, std::abs(kCityCoordinateSum) * 1e-9);
  EXPECT_NEAR(squared_sum(city()), kCitySquaredSum, kCitySquaredSum * 1e-9);
}

TEST(BuiltinCornell, SizeAndLights) {
  const SceneDescription& s = cornell();
  ASSERT_EQ(s.lights.size(), 2u);
  const Aabbd box = bounds(s);
  for (const auto& l : s.lights) {
    EXPECT_TRUE(box.contains(l.light.position)) << "inside the room";
    EXPECT_GT(l.light.position.y, box.lo.y + 0.9 * box.extent().y) << "near the ceiling";
  }
  int mirrors = 0, glasses = 0;
  for (const MeshSource& m : s.meshes) {
    const Material& mat = s.materials[m.material];
    mirrors += mat.transmittance == 0 && mat.specular.r > 0.5f;
    glasses += mat.transmittance > 0 && mat.ior > 1;
  }
  EXPECT_EQ(mirrors, 1);
  EXPECT_EQ(glasses, 1);
}

TEST(BuiltinCornell, WellFormed) { expect_well_formed(cornell(), "cornell"); }

TEST(BuiltinCornell, BoxesAndWallsWoundOutwardAndLightsOutside) {
  EXPECT_EQ(expect_outward(cornell()), 2u);  // the tall and the short box
}

TEST(BuiltinCornell, DeterministicAndGolden) {
  expect_same(make_builtin_scene("cornell"), cornell());
  EXPECT_EQ(cornell().triangle_count(), kCornellTriangles);
  EXPECT_NEAR(coordinate_sum(cornell()), kCornellCoordinateSum,
              std::abs(kCornellCoordinateSum) * 1e-9);
  EXPECT_NEAR(squared_sum(cornell()), kCornellSquaredSum, kCornellSquaredSum * 1e-9);
}

}  // namespace
}  // namespace lvbrt

namespace lvbrt {
namespace {

TEST(BuiltinScenes, TessellationAppliesToTheirSpheres) {
  const SceneDescription coarse = make_builtin_scene("city", 8), fine = make_builtin_scene("city");
  EXPECT_LT(coarse.triangle_count(), fine.triangle_count());
  EXPECT_LT(make_builtin_scene("cornell", 8).triangle_count(), make_builtin_scene("cornell").triangle_count());
  EXPECT_EQ(make_builtin_scene("cornell", kDefaultTessellation).triangle_count(), make_builtin_scene("cornell").triangle_count());
}

}  // namespace
}  // namespace lvbrt
