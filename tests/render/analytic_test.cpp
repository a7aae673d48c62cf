// Renders of hand-built scenes checked against closed-form answers, per pixel in linear
// space before quantization: the exact shadow of a square occluder under a point light,
// Lambert's cosine law, a shiny plane (kd cos + ks (r.v)^n), a mirror showing a lit wall, a
// refracting slab in front of one, a textured quad, and the counters of each.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <optional>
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
  void quad(Vec3f a, Vec3f b, Vec3f c, Vec3f d, std::uint32_t mat, std::uint32_t texture = kNoIndex,
            std::array<Vec2f, 4> uv = {}) {
    const auto base = static_cast<std::uint32_t>(scene.positions.size());
    scene.positions.insert(scene.positions.end(), {a, b, c, d});
    const auto uv_base = static_cast<std::uint32_t>(scene.uvs.size());
    if (texture != kNoIndex) scene.uvs.insert(scene.uvs.end(), uv.begin(), uv.end());
    MeshInfo mesh;
    mesh.material = mat;
    mesh.texture = texture;
    mesh.first_triangle = static_cast<std::uint32_t>(scene.triangles.size());
    mesh.triangle_count = 2;
    const auto mesh_index = static_cast<std::uint32_t>(scene.meshes.size());
    scene.meshes.push_back(mesh);
    Triangle t0, t1;
    t0.v = {base, base + 1, base + 2};
    t1.v = {base, base + 2, base + 3};
    t0.mesh = t1.mesh = mesh_index;
    if (texture != kNoIndex) {
      t0.t = {uv_base, uv_base + 1, uv_base + 2};
      t1.t = {uv_base, uv_base + 2, uv_base + 3};
    }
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
        EXPECT_NEAR(c.r, kd * cosine[i], 1e-5) << "Lambert at " << x << "," << y;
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
// A closed glass slab (T = 0.5, ior 1.5) between z = -1 and z = 0 over [-10, 10]^2, both
// faces wound outwards.
void add_glass_slab(QuadScene& q) {
  Material glass = matte(0);
  glass.transmittance = 0.5f;
  glass.ior = 1.5f;
  const std::uint32_t g = q.material(glass);
  q.vertical(0, -10, 10, -10, 10, g);
  q.vertical(-1, -10, 10, -10, 10, g, true);
}

TEST(Analytic, GlassSlabTransmitsTSquared) {
  QuadScene q;
  add_glass_slab(q);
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

// --- Per-pixel closed forms ------------------------------------------------------------------
// Each expected value is computed in double from the pixel's camera ray (the same float ray
// the renderer traces), with the shading model of docs/render.md written out here.

constexpr double kLinearTolerance = 1e-5;  // per channel, linear RGB, before quantization

Vec3d dir_to(const Vec3d& from, const Vec3d& to) { return normalize(to - from); }

/// Checks every pixel of `image` against `expected(ray)` (nullopt: not judged) and returns the
/// number judged; the largest difference is printed.
std::size_t expect_per_pixel(const Camera& cam, const Image& image,
                             const std::function<std::optional<Vec3d>(const Vec3d&, const Vec3d&)>& expected,
                             const char* what) {
  const Pinhole pinhole(cam);
  std::size_t judged = 0, failures = 0;
  double worst = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Ray ray = pinhole.ray(x + 0.5, y + 0.5);
      const std::optional<Vec3d> e = expected(Vec3d(ray.org), Vec3d(ray.dir));
      if (!e) continue;
      ++judged;
      const Rgb& c = image.at(x, y);
      const double err = std::max({std::abs(c.r - e->x), std::abs(c.g - e->y), std::abs(c.b - e->z)});
      worst = std::max(worst, err);
      if (err > kLinearTolerance && ++failures <= 5)
        ADD_FAILURE() << what << " at pixel " << x << "," << y << ": got (" << c.r << ", " << c.g << ", " << c.b
                      << "), closed form (" << e->x << ", " << e->y << ", " << e->z << ")";
    }
  EXPECT_EQ(failures, 0u) << what << ": pixels off by more than " << kLinearTolerance;
  std::printf("  %s: %zu pixels judged, largest difference %.2e\n", what, judged, worst);
  return judged;
}

Vec3d rgb(const Rgb& c) { return {c.r, c.g, c.b}; }
Vec3d times(const Vec3d& a, const Vec3d& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }

// Phong's term ks (r.v)^n for a unit normal n, light direction l and view direction v.
double phong(const Vec3d& n, const Vec3d& l, const Vec3d& v, double shininess) {
  const Vec3d r = n * (2 * dot(n, l)) - l;  // l mirrored about n
  const double rv = dot(r, v);
  return rv > 0 ? std::pow(rv, shininess) : 0.0;
}

// A shiny plane under one light, seen at an angle with the highlight in view: every pixel is
// ambient + light (kd (n.l) + ks (r.v)^n) (the mirror term sees the black background).
TEST(Analytic, ShinyPlaneIsLambertPlusPhongPerPixel) {
  QuadScene q;
  Material m;
  m.ambient = {0.05f, 0.1f, 0.15f};
  m.diffuse = {0.3f, 0.2f, 0.1f};
  m.specular = {0.6f, 0.5f, 0.4f};
  m.shininess = 24;
  q.horizontal(0, -100, 100, -100, 100, q.material(m));
  q.scene.ambient = {0.5f, 0.5f, 0.5f};
  const Vec3d light{0.5, 4, -6};
  const Vec3d light_color{1, 0.9, 0.8};
  q.scene.lights.push_back({light, {1, 0.9f, 0.8f}, ""});
  q.scene.camera = {{0, 4, 6}, {0, 0, 0}, {0, 1, 0}, 40, 1e-3, 64, 48};
  const RenderResult r = q.render_with();
  std::size_t highlight = 0;
  const std::size_t judged = expect_per_pixel(
      q.scene.camera, r.image,
      [&](const Vec3d& o, const Vec3d& d) -> std::optional<Vec3d> {
        const Vec3d p = o + d * (-o.y / d.y);
        const Vec3d n{0, 1, 0}, l = dir_to(p, light);
        const double spec = phong(n, l, -d, m.shininess);
        highlight += spec > 0.05 && spec < 0.95;
        const Vec3d direct = rgb(m.diffuse) * l.y + rgb(m.specular) * spec;
        return times(rgb(q.scene.ambient), rgb(m.ambient)) + times(light_color, direct);
      },
      "shiny plane");
  EXPECT_EQ(judged, 64u * 48u);
  EXPECT_GT(highlight, 300u) << "the highlight's slope should cover many pixels";
  EXPECT_EQ(r.stats.reflection_rays, 64u * 48u);
  EXPECT_EQ(r.stats.reflection_hits, 0u);
  EXPECT_EQ(r.stats.lights[0].traced, 64u * 48u);
  EXPECT_EQ(r.stats.lights[0].occluded, 0u);
}

// A mirror floor (specular only) in front of a matte wall: a floor pixel is the floor's own
// Phong term plus ks times the wall's Lambert term where the mirrored ray meets the wall; a
// wall pixel is Lambert. The floor's shadow rays run away from the wall, the wall's above the
// floor: nothing is shadowed.
TEST(Analytic, MirrorShowsTheLitWallPerPixel) {
  QuadScene q;
  Material mirror = matte(0);
  mirror.specular = {0.5f, 0.6f, 0.7f};
  mirror.shininess = 8;
  Material wall = matte(0);
  wall.diffuse = {0.8f, 0.7f, 0.6f};
  // Coordinates within 10: secondary rays start 2^-16 of the largest coordinate off the
  // surface (render.md, robust ray origins), which then moves no value by 1e-5.
  q.horizontal(0, -10, 10, -5, 10, q.material(mirror));
  q.vertical(-5, -10, 10, 0, 10, q.material(wall));
  const Vec3d light{1, 3, 2};
  q.scene.lights.push_back({light, {1, 1, 1}, ""});
  q.scene.camera = {{0, 1.5, 4}, {0, 0.5, -5}, {0, 1, 0}, 50, 1e-3, 64, 48};
  const RenderResult r = q.render_with();
  const auto wall_lambert = [&](const Vec3d& w) { return rgb(wall.diffuse) * dir_to(w, light).z; };
  std::size_t floor_hits = 0, floor_pixels = 0, wall_pixels = 0;
  expect_per_pixel(
      q.scene.camera, r.image,
      [&](const Vec3d& o, const Vec3d& d) -> std::optional<Vec3d> {
        const Vec3d p = o + d * (-o.y / d.y);  // the floor's plane
        if (d.y >= 0 || p.z <= -5) {
          const Vec3d w = o + d * ((-5 - o.z) / d.z);
          if (w.y < 1e-3) return std::nullopt;  // through the crease: either surface
          ++wall_pixels;
          return wall_lambert(w);
        }
        ++floor_hits;
        if (p.z < -5 + 1e-3) return std::nullopt;
        ++floor_pixels;
        const Vec3d n{0, 1, 0};
        const Vec3d mirrored{d.x, -d.y, d.z};
        const Vec3d w = p + mirrored * ((-5 - p.z) / mirrored.z);
        return rgb(mirror.specular) * phong(n, dir_to(p, light), -d, mirror.shininess) +
               times(rgb(mirror.specular), wall_lambert(w));
      },
      "mirror");
  EXPECT_GT(floor_pixels, 1000u);
  EXPECT_GT(wall_pixels, 300u);
  EXPECT_EQ(r.stats.reflection_rays, floor_hits);
  EXPECT_EQ(r.stats.reflection_hits, floor_hits);
}

// A glass slab (T = 0.5, ior 1.5, two parallel faces) seen at an angle in front of a matte
// wall lit from between the two: the ray bends in, runs through the slab, bends back out
// parallel to itself but shifted, and meets the wall where Snell's law says; the pixel is
// T^2 times the wall's Lambert term there.
TEST(Analytic, RefractingSlabShiftsTheLitWallPerPixel) {
  QuadScene q;
  add_glass_slab(q);  // coordinates within 10, as for the mirror
  Material wall = matte(0);
  wall.diffuse = {0.8f, 0.7f, 0.6f};
  q.vertical(-6, -10, 10, -10, 10, q.material(wall));
  const Vec3d light{0.5, 0.3, -3};
  q.scene.lights.push_back({light, {1, 1, 1}, ""});
  q.scene.camera = {{3, 1.5, 8}, {0, 0, -6}, {0, 1, 0}, 30, 1e-3, 48, 48};
  const RenderResult r = q.render_with();
  // Snell's law in vector form for a unit d against the unit normal n facing it.
  const auto snell = [](const Vec3d& d, const Vec3d& n, double eta) {
    const double cos_i = -dot(d, n);
    const double cos_t = std::sqrt(1 - eta * eta * (1 - cos_i * cos_i));
    return normalize(d * eta + n * (eta * cos_i - cos_t));
  };
  std::size_t shifted = 0;
  const std::size_t judged = expect_per_pixel(
      q.scene.camera, r.image,
      [&](const Vec3d& o, const Vec3d& d) -> std::optional<Vec3d> {
        const Vec3d n{0, 0, 1};
        const Vec3d p1 = o + d * (-o.z / d.z);
        const Vec3d inside = snell(d, n, 1 / 1.5);
        const Vec3d p2 = p1 + inside * ((-1 - p1.z) / inside.z);
        const Vec3d out = snell(inside, n, 1.5);
        const Vec3d w = p2 + out * ((-6 - p2.z) / out.z);
        const Vec3d straight = o + d * ((-6 - o.z) / d.z);
        const Vec3d value = rgb(wall.diffuse) * (0.25 * dir_to(w, light).z);
        shifted += std::abs(value.x - 0.25 * wall.diffuse.r * dir_to(straight, light).z) > 1e-3;
        return value;
      },
      "refracting slab");
  EXPECT_EQ(judged, 48u * 48u);
  EXPECT_GT(shifted, judged / 2) << "the slab's shift should change most pixels";
  EXPECT_EQ(r.stats.refraction_rays, 2u * 48u * 48u);
  EXPECT_EQ(r.stats.refraction_hits, 2u * 48u * 48u);
  EXPECT_EQ(r.stats.total_internal_reflections, 0u);
}

// sRGB decoding (IEC 61966-2-1) of an 8-bit code, for the texture reference.
double srgb_to_linear(std::uint8_t code) {
  const double c = code / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// A 4x2 texture on a quad with uv = (x / 4, y / 2) (so u and v run past [0, 1] and wrap),
// seen head-on with 8 pixels per texel: each pixel is the bilinear mix of the four texel
// centres around its uv (v = 0 at the bottom row), times ambient + kd (n.l).
TEST(Analytic, TexturedQuadIsBilinearBetweenTexelCentresPerPixel) {
  QuadScene q;
  auto tex = std::make_shared<Texture>();
  tex->name = "checker";
  tex->width = 4;
  tex->height = 2;
  tex->rgb = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255,     // top row
              10, 20, 30, 200, 100, 50, 128, 128, 128, 0, 0, 0};  // bottom row
  q.scene.textures.push_back(tex);
  Material m;
  m.ambient = {0.3f, 0.3f, 0.3f};
  m.diffuse = {0.6f, 0.5f, 0.4f};
  q.scene.ambient = {1, 1, 1};
  const float x0 = -2, x1 = 6, y0 = -1, y1 = 3;
  q.quad({x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}, q.material(m), 0,
         {Vec2f{x0 / 4, y0 / 2}, Vec2f{x1 / 4, y0 / 2}, Vec2f{x1 / 4, y1 / 2}, Vec2f{x0 / 4, y1 / 2}});
  const Vec3d light{2, 1, 5};
  q.scene.lights.push_back({light, {1, 1, 1}, ""});
  // 32 x 16 pixels over x in [0, 4], y in [0, 2]: 8 pixels per texel in each direction.
  q.scene.camera = {{2, 1, 6}, {2, 1, 0}, {0, 1, 0}, 2 * std::atan(1.0 / 6) * 180 / std::numbers::pi, 1e-3, 32, 16};
  const RenderResult r = q.render_with();
  const auto texel = [&](long long x, long long y) {
    const int tx = static_cast<int>(((x % 4) + 4) % 4), ty = static_cast<int>(((y % 2) + 2) % 2);
    const std::uint8_t* p = &tex->rgb[static_cast<std::size_t>(ty * 4 + tx) * 3];
    return Vec3d{srgb_to_linear(p[0]), srgb_to_linear(p[1]), srgb_to_linear(p[2])};
  };
  const std::size_t judged = expect_per_pixel(
      q.scene.camera, r.image,
      [&](const Vec3d& o, const Vec3d& d) -> std::optional<Vec3d> {
        const Vec3d p = o + d * (-o.z / d.z);
        const double u = p.x / 4, v = p.y / 2;
        // Texel centres at integers: column u*W - 1/2, row from the top (1 - v)*H - 1/2.
        const double cx = u * 4 - 0.5, cy = (1 - v) * 2 - 0.5;
        const double fx = std::floor(cx), fy = std::floor(cy), ax = cx - fx, ay = cy - fy;
        const auto ix = static_cast<long long>(fx), iy = static_cast<long long>(fy);
        const Vec3d t = (texel(ix, iy) * (1 - ax) + texel(ix + 1, iy) * ax) * (1 - ay) +
                        (texel(ix, iy + 1) * (1 - ax) + texel(ix + 1, iy + 1) * ax) * ay;
        return times(t, rgb(m.ambient) + rgb(m.diffuse) * dir_to(p, light).z);
      },
      "textured quad");
  EXPECT_EQ(judged, 32u * 16u);
}

}  // namespace
}  // namespace lvbrt
