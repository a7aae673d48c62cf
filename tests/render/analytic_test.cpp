// Renders of hand-built scenes checked against closed-form answers: the exact shadow of a
// square occluder under a point light, Lambert's cosine law, a mirror and a glass slab.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/render/renderer.h"
#include "lvbrt/scene/pinhole.h"

namespace lvbrt {
namespace {

/// A scene of axis-aligned quads (two triangles each, no vertex normals).
struct QuadScene {
  Scene scene;

  QuadScene() {
    scene.ambient = {0, 0, 0};
    scene.background = {0, 0, 0};
  }
  std::uint32_t material(const Material& m) {
    scene.materials.push_back(m);
    return static_cast<std::uint32_t>(scene.materials.size() - 1);
  }
  // Quad at height y over [x0,x1] x [z0,z1] (horizontal), normal +y.
  void horizontal(float y, float x0, float x1, float z0, float z1, std::uint32_t mat) {
    quad({x0, y, z1}, {x1, y, z1}, {x1, y, z0}, {x0, y, z0}, mat);
  }
  // Quad at depth z over [x0,x1] x [y0,y1], winding normal +z (or -z when `back`).
  void vertical(float z, float x0, float x1, float y0, float y1, std::uint32_t mat, bool back = false) {
    if (back)
      quad({x0, y0, z}, {x0, y1, z}, {x1, y1, z}, {x1, y0, z}, mat);
    else
      quad({x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}, mat);
  }
  void quad(Vec3f a, Vec3f b, Vec3f c, Vec3f d, std::uint32_t mat) {
    const auto base = static_cast<std::uint32_t>(scene.positions.size());
    scene.positions.insert(scene.positions.end(), {a, b, c, d});
    MeshInfo mesh;
    mesh.material = mat;
    mesh.first_triangle = static_cast<std::uint32_t>(scene.triangles.size());
    mesh.triangle_count = 2;
    const auto mesh_index = static_cast<std::uint32_t>(scene.meshes.size());
    scene.meshes.push_back(mesh);
    Triangle t0, t1;
    t0.v = {base, base + 1, base + 2};
    t1.v = {base, base + 2, base + 3};
    t0.mesh = t1.mesh = mesh_index;
    scene.triangles.push_back(t0);
    scene.triangles.push_back(t1);
  }
  RenderResult render_with(const RenderOptions& options = {}) const {
    const KdTree tree = KdTree::build(scene.triangle_vertices());
    return render(scene, tree, options);
  }
};

Material matte(float kd) {
  Material m;
  m.ambient = {0, 0, 0};
  m.diffuse = {kd, kd, kd};
  return m;
}

// Floor y = 0 over [-10, 10]^2, square occluder [-1, 1]^2 at y = 2, light at (2.5, 6, -1.5),
// camera straight above. Each pixel's floor point P is in shadow exactly when the segment
// P -> light crosses the occluder; the test checks every pixel whose 3x3 neighbourhood has one
// class (the 1-pixel border around the shadow edge may be either), and the lit value against
// Lambert's law: kd · cos(angle between the normal and the light).
TEST(Analytic, SquareOccluderShadowAndLambert) {
  QuadScene q;
  const float kd = 0.8f;
  q.horizontal(0, -10, 10, -10, 10, q.material(matte(kd)));
  Material occluder = matte(0);
  occluder.ambient = {1, 0, 0};
  q.horizontal(2, -1, 1, -1, 1, q.material(occluder));
  q.scene.ambient = {0.5f, 0.5f, 0.5f};  // only the occluder has an ambient colour
  const Vec3d light{2.5, 6, -1.5};
  q.scene.lights.push_back({light, {1, 1, 1}, ""});
  Camera& cam = q.scene.camera;
  cam.from = {0, 20, 0};
  cam.at = {0, 0, 0};
  cam.up = {0, 0, -1};
  cam.fov_y_deg = 40;
  cam.width = cam.height = 96;
  const RenderResult r = q.render_with();

  enum Class { kLit, kShadow, kOccluder, kOff };
  const Pinhole pinhole(cam);
  std::vector<Class> cls(static_cast<std::size_t>(cam.width) * cam.height);
  std::vector<double> cosine(cls.size());
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Ray ray = pinhole.ray(x + 0.5, y + 0.5);
      const Vec3d o(ray.org), d(ray.dir);
      const Vec3d top = o + d * ((2 - o.y) / d.y);
      const Vec3d p = o + d * (-o.y / d.y);
      const std::size_t i = static_cast<std::size_t>(y) * cam.width + x;
      if (std::abs(top.x) <= 1 && std::abs(top.z) <= 1) {
        cls[i] = kOccluder;
      } else if (std::abs(p.x) > 10 || std::abs(p.z) > 10) {
        cls[i] = kOff;
      } else {
        const Vec3d s = p + (light - p) * (2 / light.y);  // where P -> light crosses y = 2
        cls[i] = std::abs(s.x) < 1 && std::abs(s.z) < 1 ? kShadow : kLit;
        cosine[i] = (light.y - p.y) / length(light - p);
      }
    }
  int lit = 0, shadow = 0;
  for (int y = 1; y + 1 < cam.height; ++y)
    for (int x = 1; x + 1 < cam.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * cam.width + x;
      bool uniform = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) uniform = uniform && cls[i + dy * cam.width + dx] == cls[i];
      if (!uniform) continue;
      const Rgb& c = r.image.at(x, y);
      if (cls[i] == kShadow) {
        ++shadow;
        EXPECT_EQ(c.r, 0.0f) << "expected shadow at " << x << "," << y;
      } else if (cls[i] == kLit) {
        ++lit;
        EXPECT_NEAR(c.r, kd * cosine[i], 2e-5) << "Lambert at " << x << "," << y;
        EXPECT_EQ(c.r, c.g);
      } else if (cls[i] == kOccluder) {
        EXPECT_NEAR(c.r, 0.5f, 1e-6f);  // ambient only: the light is above the occluder
        EXPECT_EQ(c.g, 0.0f);
      }
    }
  EXPECT_GT(shadow, 100);
  EXPECT_GT(lit, 3000);
  // One hit per pixel, one light: every floor hit is a shadow test; the underside of nothing
  // faces away, so nothing is skipped.
  EXPECT_EQ(r.stats.primary_rays, 96u * 96u);
  EXPECT_EQ(r.stats.lights.at(0).tests, r.stats.primary_hits);
  EXPECT_EQ(r.stats.lights[0].facing_away, 0u);
  EXPECT_EQ(r.stats.lights[0].traced, r.stats.lights[0].tests);
  EXPECT_GT(r.stats.lights[0].occluded, static_cast<std::uint64_t>(shadow));
}

// A light below the floor faces away from every floor point: no rays, counted apart.
TEST(Analytic, LightBehindTheSurfaceNeedsNoRay) {
  QuadScene q;
  q.horizontal(0, -10, 10, -10, 10, q.material(matte(0.8f)));
  q.scene.lights.push_back({{0, 5, 0}, {1, 1, 1}, "above"});
  q.scene.lights.push_back({{0, -5, 0}, {1, 1, 1}, "below"});
  q.scene.camera = {{0, 20, 0}, {0, 0, 0}, {0, 0, -1}, 30, 1e-3, 32, 32};
  const RenderResult r = q.render_with();
  const RenderStats& s = r.stats;
  EXPECT_EQ(s.primary_hits, 32u * 32u);
  EXPECT_EQ(s.lights[1].tests, s.primary_hits);
  EXPECT_EQ(s.lights[1].facing_away, s.primary_hits);
  EXPECT_EQ(s.lights[1].traced, 0u);
  EXPECT_EQ(s.lights[0].traced, s.primary_hits);
  EXPECT_EQ(s.lights[0].occluded, 0u);
}

// A perfect mirror floor under a camera looking down shows the background times the specular
// colour; with max depth 0 it is black.
TEST(Analytic, MirrorReflectsTheBackground) {
  QuadScene q;
  Material mirror = matte(0);
  mirror.specular = {0.5f, 0.25f, 1};
  q.horizontal(0, -10, 10, -10, 10, q.material(mirror));
  q.scene.background = {0.2f, 0.4f, 0.8f};
  q.scene.camera = {{0, 5, 0}, {0, 0, 0}, {0, 0, -1}, 30, 1e-3, 16, 16};
  RenderResult r = q.render_with();
  for (const Rgb& c : r.image.pixels) {
    EXPECT_FLOAT_EQ(c.r, 0.1f);
    EXPECT_FLOAT_EQ(c.g, 0.1f);
    EXPECT_FLOAT_EQ(c.b, 0.8f);
  }
  EXPECT_EQ(r.stats.reflection_rays, 256u);
  EXPECT_EQ(r.stats.reflection_hits, 0u);
  RenderOptions o;
  o.max_depth = 0;
  r = q.render_with(o);
  for (const Rgb& c : r.image.pixels) EXPECT_EQ(c.b, 0.0f);
  EXPECT_EQ(r.stats.depth_limited, 256u);
}

// A glass slab (two parallel faces, T = 0.5, ior 1.5) in front of the background passes
// T^2 of it: two refractions per pixel, and the parallel faces cancel the bending.
TEST(Analytic, GlassSlabTransmitsTSquared) {
  QuadScene q;
  Material glass = matte(0);
  glass.transmittance = 0.5f;
  glass.ior = 1.5f;
  const std::uint32_t g = q.material(glass);
  q.vertical(0, -10, 10, -10, 10, g);
  q.vertical(-1, -10, 10, -10, 10, g, true);  // a closed slab: both faces wound outwards
  q.scene.background = {0.4f, 0.8f, 1.0f};
  q.scene.camera = {{0, 0, 10}, {0, 0, 0}, {0, 1, 0}, 20, 1e-3, 16, 16};
  const RenderResult r = q.render_with();
  for (const Rgb& c : r.image.pixels) {
    EXPECT_NEAR(c.r, 0.1f, 1e-6f);
    EXPECT_NEAR(c.b, 0.25f, 1e-6f);
  }
  EXPECT_EQ(r.stats.refraction_rays, 2u * 256u);
  EXPECT_EQ(r.stats.refraction_hits, 256u);
  EXPECT_EQ(r.stats.total_internal_reflections, 0u);
}

// Inside a glass block (ior 1.5) a ray meeting the face beyond the critical angle reflects
// totally: the camera inside, looking steeply at a face, sees no refraction leave.
TEST(Analytic, TotalInternalReflectionInsideGlass) {
  QuadScene q;
  Material glass = matte(0);
  glass.transmittance = 1;
  glass.ior = 1.5f;
  const std::uint32_t g = q.material(glass);
  // The viewer is inside the glass behind a face at z = 0 whose winding faces +z (outwards).
  q.vertical(0, -100, 100, -100, 100, g);
  q.scene.background = {1, 1, 1};
  // 60 degrees from the normal > critical angle 41.8 degrees.
  q.scene.camera = {{0, 0, -1}, {std::sqrt(3.0), 0, 0}, {0, 1, 0}, 2, 1e-3, 4, 4};
  RenderOptions o;
  o.max_depth = 1;
  const RenderResult r = q.render_with(o);
  EXPECT_EQ(r.stats.total_internal_reflections, 16u);
  EXPECT_EQ(r.stats.refraction_rays, 0u);
  EXPECT_EQ(r.stats.reflection_rays, 16u);
  for (const Rgb& c : r.image.pixels) EXPECT_FLOAT_EQ(c.g, 1.0f);  // all of T reflected to the background
}

}  // namespace
}  // namespace lvbrt
