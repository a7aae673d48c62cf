// Shadow culling with the per-triangle visibility classes: on random and adversarial scenes,
// both built-in scenes and the shared scenes, every decided test is checked against the full
// ray (0 wrong decisions) and the image equals the render without culling bit for bit.

#include <gtest/gtest.h>

#include <random>

#include "lvbrt/io/scene_loader.h"
#include "lvbrt/render/renderer.h"
#include "lvbrt/scene/builtin_scenes.h"
#include "lvbrt/visibility/triangle_classes.h"
#include "support/random_scene.h"
#include "support/test_scenes.h"

namespace lvbrt {
namespace {

#ifdef NDEBUG
constexpr int kRandomScenes = 500;
#else
constexpr int kRandomScenes = 30;
#endif

struct Outcome {
  std::uint64_t tests = 0, decided = 0, wrong = 0;
  bool identical = false;
};

Outcome render_with_classes(const Scene& scene, const ClassOptions& options, int max_depth, bool embree = false) {
  const std::vector<TriangleVertices> triangles = scene.triangle_vertices();
  const KdTree tree = KdTree::build(triangles);
  const ClassResult classes = compute_triangle_classes(tree, scene.light_positions_float(), options);
  RenderOptions render_options;
  render_options.max_depth = max_depth;
  const ClassShadowPolicy policy(classes.table, &tree);
  RenderResult off, on;
  if (embree) {
    const EmbreeScene e(triangles);
    off = render(scene, e, render_options);
    on = render(scene, e, render_options, policy);
  } else {
    off = render(scene, tree, render_options);
    on = render(scene, tree, render_options, policy);
  }
  Outcome o;
  for (const ClassLightCounts& c : policy.counts()) {
    o.tests += c.decided_lit + c.decided_shadowed + c.traced;
    o.decided += c.decided_lit + c.decided_shadowed;
    o.wrong += c.wrong_lit + c.wrong_shadowed;
  }
  o.identical = off.image.pixels == on.image.pixels;
  return o;
}

// Random soups with a closed box (lights inside it sometimes), a flat grid of touching
// coplanar triangles, a light on the grid's plane, all scaled by 1e-3 .. 1e4.
Scene adversarial_scene(std::mt19937_64& rng, int i) {
  Scene s = testing::random_scene(rng);
  const auto add = [&](Vec3f a, Vec3f b, Vec3f c) {
    Triangle t;
    for (int k = 0; k < 3; ++k) t.v[k] = static_cast<std::uint32_t>(s.positions.size() + k);
    s.positions.insert(s.positions.end(), {a, b, c});
    s.triangles.push_back(t);
  };
  if (i % 2 == 0) {  // a floor grid at y = -1
    for (int x = -3; x < 3; ++x)
      for (int z = -3; z < 3; ++z) {
        const Vec3f p{x * 0.5f, -1, z * 0.5f};
        add(p, p + Vec3f{0.5f, 0, 0}, p + Vec3f{0, 0, 0.5f});
        add(p + Vec3f{0.5f, 0, 0}, p + Vec3f{0.5f, 0, 0.5f}, p + Vec3f{0, 0, 0.5f});
      }
    if (i % 4 == 0) s.lights.push_back({Vec3d{0.2, -1, 0.3}, Rgb{0.5f, 0.5f, 0.5f}, ""});  // on the floor's plane
  }
  if (i % 3 == 0) {  // a closed box, with a light inside
    const Vec3f lo{-0.4f, -0.4f, -0.4f}, hi{0.4f, 0.4f, 0.4f};
    const Vec3f c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z},
                        {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {lo.x, hi.y, hi.z}, {hi.x, hi.y, hi.z}};
    const int f[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (const auto& q : f) {
      add(c[q[0]], c[q[1]], c[q[2]]);
      add(c[q[0]], c[q[2]], c[q[3]]);
    }
    s.lights.push_back({Vec3d{0.1, 0.05, -0.1}, Rgb{0.5f, 0.5f, 0.5f}, ""});
  }
  s.meshes = {MeshInfo{0, kNoIndex, 0, static_cast<std::uint32_t>(s.triangles.size()), FileLoc{"random", 0}}};
  const float scale = std::pow(10.0f, float(i % 5) - 2);  // 1e-2 .. 1e2, and 1e4 below
  const float k = i % 7 == 0 ? 1e4f : scale;
  for (Vec3f& p : s.positions) p = p * k;
  for (PointLight& l : s.lights) l.position = l.position * double(k);
  s.camera.from = s.camera.from * double(k);
  s.camera.at = s.camera.at * double(k);
  return s;
}

TEST(ClassRender, RandomAndAdversarialScenesAreExact) {
  std::mt19937_64 rng(20);
  Outcome total;
  for (int i = 0; i < kRandomScenes; ++i) {
    const Scene scene = adversarial_scene(rng, i);
    ClassOptions options;
    options.max_depth = i % 4;  // whole triangles up to three levels (parts at the limit)
    const Outcome o = render_with_classes(scene, options, i % 3);
    ASSERT_EQ(o.wrong, 0u) << "scene " << i;
    ASSERT_TRUE(o.identical) << "scene " << i;
    total.tests += o.tests;
    total.decided += o.decided;
  }
  // Random soups are cluttered; still, a good share must be decided.
  EXPECT_GT(total.decided, total.tests / 4) << total.decided << " of " << total.tests;
  std::printf("random scenes: %llu of %llu tests decided\n", (unsigned long long)total.decided,
              (unsigned long long)total.tests);
}

TEST(ClassRender, EmbreeEngineUsesTheSameClasses) {
  std::mt19937_64 rng(21);
  for (int i = 0; i < 10; ++i) {
    const Scene scene = adversarial_scene(rng, i + 1);
    const Outcome o = render_with_classes(scene, {}, 1, /*embree=*/true);
    EXPECT_EQ(o.wrong, 0u) << "scene " << i;
    EXPECT_GT(o.decided, 0u) << "scene " << i;
  }
}

TEST(ClassRender, BuiltinScenesAreExact) {
  // The city's far lights make long shafts through the whole city, whose preprocess takes
  // tens of seconds (issue 20's open speed item); its two street-level lights keep the test
  // short. Decided shares measured when written: cornell 21% at depth 1, city 14%.
#ifdef NDEBUG
  const std::vector<const char*> specs = {"builtin:cornell", "builtin:city"};
#else
  const std::vector<const char*> specs = {"builtin:cornell"};  // the city's gather is too slow unoptimized
#endif
  for (const char* spec : specs) {
    Diagnostics d;
    Scene scene = snapshot(load_scene(spec, {}, d), 0);
    if (scene.lights.size() > 2) scene.lights.erase(scene.lights.begin(), scene.lights.end() - 2);
    scene.camera.width = 96;
    scene.camera.height = 72;
    ClassOptions options;
    options.max_depth = 1;
    const Outcome o = render_with_classes(scene, options, 1);
    EXPECT_EQ(o.wrong, 0u) << spec;
    EXPECT_TRUE(o.identical) << spec;
    EXPECT_GT(o.decided, o.tests / 20) << spec << ": " << o.decided << " of " << o.tests;
    std::printf("%s: %llu of %llu tests decided\n", spec, (unsigned long long)o.decided, (unsigned long long)o.tests);
  }
}

// The shared scenes at reduced resolution, reflections and refractions included: every
// decided test traced again (0 wrong) and the image identical to culling off. Unoptimized
// (the sanitizer build) only the bunny at depth 0: the others' preprocess takes minutes there.
TEST(ClassRender, SharedScenesAreExact) {
#ifdef NDEBUG
  const std::vector<const char*> scenes = {"bart/kitchen/kitchen_paper.aff", "bart/robots/robots_paper.aff",
                                           "stanford-bunny/bunny.aff"};
  const int depth = 3, width = 160, height = 90;
#else
  const std::vector<const char*> scenes = {"stanford-bunny/bunny.aff"};
  const int depth = 0, width = 32, height = 18;
#endif
  for (const char* rel : scenes) {
    LVBRT_REQUIRE_SCENE(path, rel);
    Diagnostics d;
    Scene scene = snapshot(load_scene(path.string(), {}, d), 0);
    scene.camera.width = width;
    scene.camera.height = height;
    ClassOptions options;
    options.max_depth = depth;
    const Outcome o = render_with_classes(scene, options, 2);
    EXPECT_EQ(o.wrong, 0u) << rel;
    EXPECT_TRUE(o.identical) << rel;
    EXPECT_GT(o.decided, o.tests / 10) << rel << ": " << o.decided << " of " << o.tests;
    std::printf("%s: %llu of %llu tests decided\n", rel, (unsigned long long)o.decided, (unsigned long long)o.tests);
  }
}

TEST(ClassTable, LookupPicksThePartHoldingThePoint) {
  // Distinct classes in a two-level table: lookup must return the class of the part whose
  // closed region holds (u, v), checked against the parts' corners in barycentric space.
  std::vector<std::uint32_t> nodes(8);
  for (int k = 0; k < 4; ++k) nodes[4 + k] = k % 3;      // block 1: corner parts of part 3
  nodes[0] = 0, nodes[1] = 1, nodes[2] = 2, nodes[3] = (1u << 2) | ClassTable::kSplit;
  const ClassTable table(1, 1, {(0u << 2) | ClassTable::kSplit}, nodes);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> unit(0, 1);
  for (int i = 0; i < 10000; ++i) {
    float u = unit(rng), v = unit(rng);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const double w = 1.0 - u - v;
    int expect;
    if (u > 0.5) expect = 1;
    else if (v > 0.5) expect = 2;
    else if (w > 0.5) expect = 0;
    else {
      // The middle part (corners: mid bc, mid ca, mid ab), local coordinates 1 - 2u, 1 - 2v.
      const double lu = 1 - 2.0 * u, lv = 1 - 2.0 * v;
      expect = lu > 0.5 ? 1 : lv > 0.5 ? 2 : (lu + lv < 0.5 ? 0 : 3);
      expect = expect % 3;
    }
    if (std::abs(u - 0.5) < 1e-6 || std::abs(v - 0.5) < 1e-6 || std::abs(w - 0.5) < 1e-6) continue;
    EXPECT_EQ(static_cast<int>(table.lookup(0, 0, u, v)), expect) << u << " " << v;
  }
}

}  // namespace
}  // namespace lvbrt
