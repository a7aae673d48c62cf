#include "lvbrt/scene/builtin_scenes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "lvbrt/base/diagnostics.h"
#include "lvbrt/base/error.h"
#include "lvbrt/base/splitmix64.h"
#include "lvbrt/scene/tessellate.h"

namespace lvbrt {
namespace {

// Reproducibility: the coordinates below are small dyadic rationals (random values come from
// a 1/64 grid, robot parts are in 1/32 units), so the arithmetic is exact, apart from a few
// correctly rounded divisions; FMA contraction therefore cannot change a bit. Only the
// spheres go through sin/cos (tessellate.cpp).

/// The platform-independent generator with the draws the city needs.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : gen_(seed) {}
  /// Integer in [0, n).
  int below(int n) { return static_cast<int>((gen_.next() >> 11) % static_cast<std::uint64_t>(n)); }
  /// One of the 65 values lo + (hi − lo)·k/64: exact when lo and hi are on a 1/64 grid.
  double grid(double lo, double hi) { return lo + (hi - lo) * below(65) / 64.0; }

 private:
  SplitMix64 gen_;
};

struct Builder {
  SceneDescription scene;
  FileLoc loc;
  Diagnostics diagnostics;  // builtin geometry never warns; add_triangle needs a sink

  // Meshes are filled locally and kept afterwards: references into scene.meshes would
  // dangle as it grows.
  MeshSource fresh(std::uint32_t material) const {
    MeshSource m;
    m.material = material;
    m.loc = loc;
    return m;
  }
  void keep(MeshSource&& m) {
    if (!m.triangles.empty()) scene.meshes.push_back(std::move(m));
  }
  void box(std::uint32_t material, const Vec3d& lo, const Vec3d& hi) {
    MeshSource m = fresh(material);
    append_box(m, lo, hi);
    keep(std::move(m));
  }
  std::uint32_t material(const Material& m) {
    scene.materials.push_back(m);
    return static_cast<std::uint32_t>(scene.materials.size() - 1);
  }
  void light(const Vec3d& p, Rgb color) {
    SceneDescription::LightSource& src = scene.lights.emplace_back();
    src.light.position = p;
    src.light.color = color;
    src.loc = loc;
  }
  SceneDescription finish() {
    scene.has_view = true;
    scene.stats.triangles_in_files = scene.triangle_count();
    scene.stats.zero_area_dropped = 0;
    return std::move(scene);
  }
};

Material plain(Rgb color, float ks = 0, float shine = 0) {
  return Material::from_nff(color, 1, ks, shine, 0, 1);
}

// ---- city -----------------------------------------------------------------------------

constexpr int kBlocks = 4;              // blocks per side
constexpr double kBlock = 36;           // block edge, metres
constexpr double kStreet = 14;          // street width
constexpr double kHalf = (kBlocks * kBlock + (kBlocks + 1) * kStreet) / 2;  // 107
constexpr double kCurb = 0.25;          // sidewalk height; buildings stand on it
constexpr double kFloor = 3.5;          // storey height
constexpr int kPlazaX = 0, kPlazaZ = 3;  // the block holding the glass sphere, nearest the camera
constexpr int kRobots = 40;

double block_origin(int i) { return -kHalf + kStreet + i * (kBlock + kStreet); }
double street_center(int i) { return -kHalf + kStreet / 2 + i * (kBlock + kStreet); }

struct CityMaterials {
  std::uint32_t asphalt, concrete, trim, roof_unit, robot, eyes, glass, lamp;
  std::array<std::uint32_t, 5> facades;
};

struct Footprint {
  double x0, z0, x1, z1;
};

/// One tier of a building: body, floor slabs, pillars on every facade, and a cornice.
void add_tier(MeshSource& body, MeshSource& trim, const Footprint& f, double y0, int floors,
              double pitch) {
  const double y1 = y0 + floors * kFloor;
  append_box(body, {f.x0, y0, f.z0}, {f.x1, y1, f.z1});
  // Slabs stick out 0.3125 m, pillars 0.1875 m, the cornice 0.375 m: no coplanar faces.
  for (int j = 1; j < floors; ++j) {
    const double y = y0 + j * kFloor;
    append_box(trim, {f.x0 - 0.3125, y - 0.125, f.z0 - 0.3125},
               {f.x1 + 0.3125, y + 0.125, f.z1 + 0.3125});
  }
  append_box(trim, {f.x0 - 0.375, y1 - 0.25, f.z0 - 0.375},
             {f.x1 + 0.375, y1 + 0.25, f.z1 + 0.375});
  const double top = y1 - 0.125;  // pillar tops end inside the cornice
  const auto row = [&](double a0, double a1, auto&& place) {
    const int n = std::max(2, static_cast<int>((a1 - a0) / pitch));
    for (int i = 0; i < n; ++i) place(a0 + 1 + (a1 - a0 - 2) * i / (n - 1));
  };
  row(f.x0, f.x1, [&](double x) {
    append_box(trim, {x - 0.25, y0, f.z0 - 0.1875}, {x + 0.25, top, f.z0 + 0.125});
    append_box(trim, {x - 0.25, y0, f.z1 - 0.125}, {x + 0.25, top, f.z1 + 0.1875});
  });
  row(f.z0, f.z1, [&](double z) {
    append_box(trim, {f.x0 - 0.1875, y0, z - 0.25}, {f.x0 + 0.125, top, z + 0.25});
    append_box(trim, {f.x1 - 0.125, y0, z - 0.25}, {f.x1 + 0.1875, top, z + 0.25});
  });
}

void add_building(Builder& b, const CityMaterials& mat, Rng& rng, Footprint f, int floors) {
  MeshSource body = b.fresh(mat.facades[static_cast<std::size_t>(rng.below(5))]);
  MeshSource trim = b.fresh(mat.trim);
  MeshSource roof = b.fresh(mat.roof_unit);
  const int tiers = std::min(1 + rng.below(3), std::max(1, floors / 4));
  const double pitch = rng.grid(1.5, 3);
  double y = kCurb;
  for (int t = 0, left = floors; left > 0; ++t) {
    // Lower tiers take more storeys; each setback shrinks the footprint by 1.5-3 m a side,
    // unless that would leave less than 6 m.
    const double s = rng.grid(1.5, 3);
    const bool last = t + 1 >= tiers || f.x1 - f.x0 - 2 * s < 6 || f.z1 - f.z0 - 2 * s < 6;
    const int n = last ? left : std::max(2, left * 3 / 5);
    add_tier(body, trim, f, y, n, pitch);
    y += n * kFloor;
    left -= n;
    if (left > 0) f = {f.x0 + s, f.z0 + s, f.x1 - s, f.z1 - s};
  }
  const double roof_y = y + 0.25;  // cornice top
  for (int k = 1 + rng.below(3); k > 0; --k) {
    const double w = rng.grid(1.5, 4), d = rng.grid(1.5, 4), h = rng.grid(1, 3);
    const double x = rng.grid(f.x0 + 1, f.x1 - 1 - w), z = rng.grid(f.z0 + 1, f.z1 - 1 - d);
    append_box(roof, {x, roof_y - 0.125, z}, {x + w, roof_y + h, z + d});
  }
  if (floors >= 16) {  // antenna on the tall towers
    const double cx = (f.x0 + f.x1) / 2, cz = (f.z0 + f.z1) / 2, h = rng.grid(6, 12);
    append_box(roof, {cx - 0.25, roof_y - 0.125, cz - 0.25}, {cx + 0.25, roof_y + h, cz + 0.25});
  }
  b.keep(std::move(body));
  b.keep(std::move(trim));
  b.keep(std::move(roof));
}

/// A robot about 2.3·scale m tall, built in a local frame facing +z in units of 1/32 and
/// turned by quarter turns (exact), so that append_box can still build it axis-aligned.
void add_robot(Builder& b, const CityMaterials& mat, Rng& rng, const Vec3d& at, int heading,
               bool walking) {
  const double s = rng.grid(1, 1.75) / 32;
  const int stride = walking ? 4 : 0, lift = walking ? 2 : 0;
  MeshSource body = b.fresh(mat.robot);
  MeshSource eyes = b.fresh(mat.eyes);
  const auto turn = [&](int x, int y, int z) -> Vec3d {
    switch (heading & 3) {
      case 0: return {double(x), double(y), double(z)};
      case 1: return {double(z), double(y), double(-x)};  // facing +x
      case 2: return {double(-x), double(y), double(-z)};
      default: return {double(-z), double(y), double(x)};
    }
  };
  const auto part = [&](MeshSource& m, std::array<int, 6> q) {
    const Vec3d a = at + turn(q[0], q[1], q[2]) * s, c = at + turn(q[3], q[4], q[5]) * s;
    append_box(m, min(a, c), max(a, c));
  };
  part(body, {2, lift, -4 + stride, 10, 28, 4 + stride});  // legs, one stepping forward
  part(body, {-10, 0, -4 - stride, -2, 28, 4 - stride});
  part(body, {-14, 26, -8, 14, 52, 8});                    // torso
  part(body, {16, 26, -3 - stride, 22, 50, 3 - stride});   // arms swing against the legs
  part(body, {-22, 26, -3 + stride, -16, 50, 3 + stride});
  part(body, {-3, 51, -3, 3, 55, 3});                      // neck
  part(body, {-8, 54, -7, 8, 64, 7});                      // head
  part(body, {-1, 63, -1, 1, 73, 1});                      // antenna with its knob
  part(body, {-2, 72, -2, 2, 75, 2});
  if (rng.below(2) == 0) part(body, {-9, 30, -12, 9, 46, -7});  // backpack
  part(eyes, {2, 57, 6, 5, 60, 8});
  part(eyes, {-5, 57, 6, -2, 60, 8});
  b.keep(std::move(body));
  b.keep(std::move(eyes));
}

/// Street lamp whose arm reaches from `pole` towards `light_at`; the light hangs just below
/// the arm's end.
void add_lamp(Builder& b, std::uint32_t material, const Vec3d& pole, const Vec3d& light_at,
              Rgb color) {
  MeshSource m = b.fresh(material);
  const double top = light_at.y + 0.5;
  append_box(m, {pole.x - 0.25, 0, pole.z - 0.25}, {pole.x + 0.25, top + 0.25, pole.z + 0.25});
  const Vec3d lo = min(pole, light_at), hi = max(pole, light_at);
  append_box(m, {lo.x - 0.125, top, lo.z - 0.125}, {hi.x + 0.125, top + 0.25, hi.z + 0.125});
  b.keep(std::move(m));
  b.light(light_at, color);
}

SceneDescription make_city(int tessellation) {
  Builder b;
  b.loc = FileLoc{"builtin:city", 0};
  b.scene.source = "builtin:city";
  b.scene.background = Rgb{0.53f, 0.71f, 0.92f};
  b.scene.ambient = Rgb{0.15f, 0.15f, 0.15f};
  CityMaterials mat{};
  mat.asphalt = b.material(plain({0.22f, 0.22f, 0.24f}));
  mat.concrete = b.material(plain({0.62f, 0.61f, 0.58f}));
  mat.facades = {b.material(plain({0.76f, 0.66f, 0.50f})),               // sandstone
                 b.material(plain({0.60f, 0.32f, 0.25f})),               // brick
                 b.material(plain({0.35f, 0.45f, 0.60f}, 0.3f, 40)),     // blue glass
                 b.material(plain({0.85f, 0.85f, 0.82f})),               // white
                 b.material(plain({0.35f, 0.36f, 0.40f}, 0.1f, 20))};    // dark stone
  mat.trim = b.material(plain({0.90f, 0.90f, 0.88f}));
  mat.roof_unit = b.material(plain({0.50f, 0.50f, 0.52f}, 0.2f, 30));
  mat.robot = b.material(plain({0.55f, 0.58f, 0.62f}, 0.6f, 80));
  mat.eyes = b.material(plain({1.0f, 0.85f, 0.2f}, 0.5f, 30));
  mat.glass = b.material(Material::from_nff({1, 1, 1}, 0.05f, 0.9f, 200, 0.9f, 1.5f));
  mat.lamp = b.material(plain({0.15f, 0.15f, 0.17f}, 0.3f, 40));

  b.box(mat.asphalt, {-160, -1, -160}, {160, 0, 160});
  MeshSource sidewalks = b.fresh(mat.concrete);
  Rng rng(0x6c76627274ULL);  // "lvbrt"
  for (int i = 0; i < kBlocks; ++i)
    for (int j = 0; j < kBlocks; ++j) {
      const double x = block_origin(i), z = block_origin(j);
      append_box(sidewalks, {x, 0, z}, {x + kBlock, kCurb, z + kBlock});
      if (i == kPlazaX && j == kPlazaZ) continue;
      // Taller towers towards the centre: up to 24 storeys in the middle, 4-14 at the edge.
      const double edge = std::max(std::abs(x + kBlock / 2), std::abs(z + kBlock / 2)) / kHalf;
      const auto storeys = [&] {
        const int base = 4 + rng.below(5);  // separate statements: fixed order of draws
        return base + rng.below(1 + static_cast<int>(22 * (1 - edge)));
      };
      if (rng.below(4) == 0) {  // one large building covering the block
        add_building(b, mat, rng, {x + 3, z + 3, x + kBlock - 3, z + kBlock - 3}, storeys() + 2);
        continue;
      }
      for (int lot = 0; lot < 4; ++lot) {
        const double lx = x + (lot & 1) * kBlock / 2, lz = z + (lot >> 1) * kBlock / 2;
        const Footprint f{lx + rng.grid(1, 3), lz + rng.grid(1, 3),
                          lx + kBlock / 2 - rng.grid(1, 3), lz + kBlock / 2 - rng.grid(1, 3)};
        add_building(b, mat, rng, f, storeys());
      }
    }

  // The plaza: a glass sphere on a pedestal between four planters.
  const double px = block_origin(kPlazaX) + kBlock / 2, pz = block_origin(kPlazaZ) + kBlock / 2;
  b.keep(std::move(sidewalks));
  MeshSource plaza = b.fresh(mat.concrete);
  append_box(plaza, {px - 4, kCurb, pz - 4}, {px + 4, kCurb + 1, pz + 4});
  for (int k = 0; k < 4; ++k) {
    const double cx = px + ((k & 1) ? 12 : -12), cz = pz + ((k & 2) ? 12 : -12);
    append_box(plaza, {cx - 2, kCurb, cz - 2}, {cx + 2, kCurb + 0.75, cz + 2});
  }
  b.keep(std::move(plaza));
  MeshSource sphere = b.fresh(mat.glass);  // its own mesh: it carries normals, boxes do not
  append_sphere(sphere, {px, kCurb + 1 + 9, pz}, 9, tessellation);
  b.keep(std::move(sphere));

  // Lights: a warm sun-like one, two high floodlights, one above a crossing, and two street
  // lamps low between the buildings, so that some parts of the city are in shadow.
  b.light({-220, 420, 160}, {0.70f, 0.66f, 0.58f});
  b.light({60, 140, -60}, {0.30f, 0.32f, 0.36f});
  b.light({-80, 110, -70}, {0.25f, 0.25f, 0.28f});
  b.light({street_center(3), 45, street_center(3)}, {0.30f, 0.28f, 0.24f});
  // Lamp posts stand at the kerb; their arms reach 3.5 m over the street.
  const std::array<Vec3d, 2> poles{Vec3d{street_center(1) + 6, 0, pz},
                                   Vec3d{px + 55, 0, street_center(2) + 6}};
  add_lamp(b, mat.lamp, poles[0], poles[0] + Vec3d{-3.5, 7.5, 0}, {0.45f, 0.40f, 0.30f});
  add_lamp(b, mat.lamp, poles[1], poles[1] + Vec3d{0, 7.5, -3.5}, {0.45f, 0.40f, 0.30f});

  // Robots in the streets, walking along them or standing, never closer than 4 m to each
  // other or 3 m to a lamp post.
  std::vector<Vec3d> taken;
  for (int placed = 0; placed < kRobots;) {
    const bool along_x = rng.below(2) == 0;
    const int lane = rng.below(kBlocks + 1);
    const double street = street_center(lane) + rng.grid(-4.5, 4.5);
    const double t = rng.grid(-100, 100);
    const Vec3d at = along_x ? Vec3d{t, 0, street} : Vec3d{street, 0, t};
    const bool walking = rng.below(3) != 0;
    const int heading = walking ? (along_x ? 1 : 0) + 2 * rng.below(2) : rng.below(4);
    const auto near = [&](const Vec3d& o, double dist) { return dot(o - at, o - at) < dist * dist; };
    const bool crowded = std::any_of(poles.begin(), poles.end(), [&](auto& o) { return near(o, 3); }) ||
                         std::any_of(taken.begin(), taken.end(), [&](auto& o) { return near(o, 4); });
    if (crowded) continue;
    taken.push_back(at);
    add_robot(b, mat, rng, at, heading, walking);
    ++placed;
  }

  b.scene.camera.from = {-175, 140, 215};
  b.scene.camera.at = {-4, 0, 4};
  b.scene.camera.up = {0, 1, 0};
  b.scene.camera.fov_y_deg = 40;
  b.scene.camera.hither = 0.1;
  b.scene.camera.width = 1920;
  b.scene.camera.height = 1080;
  return b.finish();
}

// ---- cornell --------------------------------------------------------------------------

constexpr double kRoom = 555;  // the classic Cornell box is about 555 mm on each side

void add_quad(MeshSource& m, const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& d) {
  const std::array<Vec3d, 4> quad{a, b, c, d};
  append_polygon(m, quad);
}

/// Box of half extent h (x, z) and height `height` standing on the floor, rotated about y
/// by the angle whose cosine and sine are c/r and s/r (a Pythagorean triple keeps it exact
/// up to one division).
void add_rotated_box(Builder& b, std::uint32_t material, double cx, double cz, double h,
                     double height, int c, int s, int r) {
  MeshSource m = b.fresh(material);
  for (int i = 0; i < 8; ++i) {
    const double x = (i & 1) ? h : -h, y = (i & 2) ? height : 0, z = (i & 4) ? h : -h;
    m.positions.push_back({cx + (c * x - s * z) / r, y, cz + (s * x + c * z) / r});
  }
  // The face table of append_box; a rotation keeps it counter-clockwise from outside.
  static constexpr std::uint32_t kFaces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                                 {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : kFaces) {
    MeshTriangle t;
    t.v = {f[0], f[1], f[2]};
    add_triangle(m, t, b.scene.stats, b.diagnostics);
    t.v = {f[0], f[2], f[3]};
    add_triangle(m, t, b.scene.stats, b.diagnostics);
  }
  b.keep(std::move(m));
}

SceneDescription make_cornell(int tessellation) {
  Builder b;
  b.loc = FileLoc{"builtin:cornell", 0};
  b.scene.source = "builtin:cornell";
  b.scene.background = Rgb{0, 0, 0};
  b.scene.ambient = Rgb{0.1f, 0.1f, 0.1f};
  const std::uint32_t white = b.material(plain({0.73f, 0.73f, 0.73f}));
  const std::uint32_t red = b.material(plain({0.63f, 0.065f, 0.05f}));
  const std::uint32_t green = b.material(plain({0.14f, 0.45f, 0.091f}));
  const std::uint32_t mirror = b.material(Material::from_nff({1, 1, 1}, 0.05f, 0.95f, 255, 0, 1));
  const std::uint32_t glass = b.material(Material::from_nff({1, 1, 1}, 0.05f, 0.9f, 200, 0.9f, 1.5f));

  // Walls wound counter-clockwise seen from inside; the front (z = 0) is open. The camera
  // looks along +z, so +x is on its left: red at x = 555, green at x = 0, as in the original.
  const double r = kRoom;
  MeshSource walls = b.fresh(white), left = b.fresh(red), right = b.fresh(green);
  add_quad(walls, {0, 0, 0}, {0, 0, r}, {r, 0, r}, {r, 0, 0});  // floor
  add_quad(walls, {0, r, 0}, {r, r, 0}, {r, r, r}, {0, r, r});  // ceiling
  add_quad(walls, {0, 0, r}, {0, r, r}, {r, r, r}, {r, 0, r});  // back
  add_quad(left, {r, 0, 0}, {r, 0, r}, {r, r, r}, {r, r, 0});
  add_quad(right, {0, 0, 0}, {0, r, 0}, {0, r, r}, {0, 0, r});
  b.keep(std::move(walls));
  b.keep(std::move(left));
  b.keep(std::move(right));

  add_rotated_box(b, white, 368, 351, 82.5, 330, 24, 7, 25);   // tall, about +16°
  add_rotated_box(b, white, 185, 169, 82.5, 165, 24, -7, 25);  // short, about -16°
  MeshSource ball = b.fresh(mirror), lens = b.fresh(glass);
  // Half the segments of the scene files' spheres (48 by default): they fill less of the view.
  const int segments = std::max(3, tessellation / 2);
  append_sphere(ball, {185, 165 + 60, 169}, 60, segments);  // resting on the short box
  append_sphere(lens, {400, 75, 120}, 75, segments);
  b.keep(std::move(ball));
  b.keep(std::move(lens));

  b.light({205, 530, 280}, {0.5f, 0.5f, 0.45f});
  b.light({350, 530, 280}, {0.5f, 0.5f, 0.45f});

  // Square image, classic camera: the open front fills the view.
  b.scene.camera.from = {r / 2, r / 2, -800};
  b.scene.camera.at = {r / 2, r / 2, 0};
  b.scene.camera.up = {0, 1, 0};
  b.scene.camera.fov_y_deg = 40;
  b.scene.camera.hither = 1;
  b.scene.camera.width = 1024;
  b.scene.camera.height = 1024;
  return b.finish();
}

}  // namespace

std::vector<std::string> builtin_scene_names() { return {"city", "cornell"}; }

SceneDescription make_builtin_scene(std::string_view name, int tessellation) {
  if (tessellation < 3) throw std::invalid_argument("make_builtin_scene: tessellation below 3");
  if (name == "city") return make_city(tessellation);
  if (name == "cornell") return make_cornell(tessellation);
  std::string known;
  for (const std::string& n : builtin_scene_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown builtin scene " + quote_text(name) + " (known: " + known + ")");
}

}  // namespace lvbrt
