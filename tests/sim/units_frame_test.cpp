// The simulated T&I engine's units and whole frames: exact latencies on a tiny tree, one TRV pass
// per node the walk visits, every ray's answer equal to the software kd-tree's (--verify) on
// the shared, built-in and random scenes in every LVB mode, conservation without deadlock on
// the smallest configurations, determinism, --no-skip identity, the units' trace replayed
// through the memory system alone, and the Shadow Culling Unit's counts against the renderer's.

#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <limits>
#include <random>
#include <string_view>
#include <vector>

#include "lvbrt/io/scene_loader.h"
#include "lvbrt/lvb/lvb_builder.h"
#include "lvbrt/render/lvb_shadow_policy.h"
#include "lvbrt/render/renderer.h"
#include "lvbrt/sim/memsys/trace_replay.h"
#include "lvbrt/sim/units/scene_image.h"
#include "lvbrt/sim/units/tni_frame.h"
#include "lvbrt/sim/units/tni_machine.h"
#include "support/random_scene.h"
#include "support/test_scenes.h"

namespace lvbrt::sim {
namespace {

// Frames are smaller in the unoptimized sanitizer build, where these tests cost minutes each;
// the Release run checks the larger frames and the kitchen.
#ifdef NDEBUG
constexpr int kRandomScenes = 50;
constexpr std::uint32_t kSharedWidth = 64, kSharedHeight = 36;
constexpr std::uint32_t kBuiltinWidth = 48, kBuiltinHeight = 27;
constexpr std::uint32_t kSecondaryWidth = 32, kSecondaryHeight = 18;
constexpr std::uint32_t kCullingWidth = 40, kCullingHeight = 24;
constexpr int kSmallConfigurations = 12;
constexpr bool kSharedKitchen = true;
#else
constexpr int kRandomScenes = 12;
constexpr std::uint32_t kSharedWidth = 24, kSharedHeight = 14;
constexpr std::uint32_t kBuiltinWidth = 24, kBuiltinHeight = 14;
constexpr std::uint32_t kSecondaryWidth = 16, kSecondaryHeight = 9;
constexpr std::uint32_t kCullingWidth = 20, kCullingHeight = 12;
constexpr int kSmallConfigurations = 6;
constexpr bool kSharedKitchen = false;
#endif

struct Prepared {
  Scene scene;
  KdTree tree;
  LvbTable bits;
};

Prepared prepare(Scene scene, LvbBounds bounds = LvbBounds::kTight) {
  Prepared p;
  p.scene = std::move(scene);
  p.tree = KdTree::build(p.scene.triangle_vertices());
  p.bits = compute_lvb(p.tree, p.scene.light_positions(), {bounds, LvbMethod::kHierarchical}).table;
  return p;
}

Prepared prepare(const std::string& spec) {
  Diagnostics diag;
  return prepare(snapshot(load_scene(spec, {}, diag), 0));
}

TniConfig frame_config(std::uint32_t w, std::uint32_t h) {
  TniConfig c;
  c.frame.width = w;
  c.frame.height = h;
  return c;
}

FrameResult run(const Prepared& p, const TniConfig& c, LvbMode mode, bool verify = true) {
  FrameOptions o;
  o.lvb = mode;
  o.verify = verify;
  return simulate_frame(p.scene, p.tree, &p.bits, c, o);
}

void expect_verified(const FrameResult& r, const std::string& what) {
  EXPECT_EQ(r.closest_mismatches, 0u) << what;
  EXPECT_EQ(r.shadow_mismatches, 0u) << what;
  EXPECT_EQ(r.verified, r.primary_rays + r.secondary_rays + r.shadow_rays + r.leaf_only_rays) << what;
}

// --- One ray at a time on a tiny known tree ------------------------------------------------

// A feed that hands out the same ray again after each result. The dispatcher hands rays to
// the traversal units round-robin, so the 25th repetition (24 units) is the first that finds
// every line it needs in its units' L1s.
class RepeatFeed final : public RayFeed {
 public:
  RepeatFeed(const MachineRay& ray, int times) : ray_(ray), left_(times) {}
  bool pull(MachineRay& out) override {
    if (left_ == 0 || waiting_) return false;
    out = ray_;
    waiting_ = true;
    --left_;
    return true;
  }
  void finished(const MachineResult& r, Cycle) override {
    results.push_back(r);
    waiting_ = false;
  }
  std::vector<MachineResult> results;

 private:
  MachineRay ray_;
  int left_;
  bool waiting_ = false;
};

// Two triangles far apart on x: the builder splits the root once, each child a leaf.
std::vector<TriangleVertices> two_triangles() {
  return {{{-2, -1, 0}, {-1, -1, 0}, {-1.5f, 1, 0}}, {{1, -1, 0}, {2, -1, 0}, {1.5f, 1, 0}}};
}

// Dispatch (1), a TRV pass (8) per node with a cycle back to the unit between two passes,
// a hop to LIST per leaf, and per triangle LIST (2) + hop + IST (36) + hop, plus one IST issue
// cycle more when the triangle's record straddles two lines (48-byte records; 64-byte ones
// never do).
TEST(TniUnits, WarmRayTakesTheLatencySum) {
  const KdTree tree = KdTree::build(two_triangles());
  for (std::uint32_t record : {48u, 64u}) {
    SCOPED_TRACE(record);
    TniConfig cfg;
    cfg.ist.triangle_bytes = record;
    MemorySystem memory(cfg.memory);
    const SceneImage image(tree, cfg.ist.triangle_bytes, 0);
    MachineRay ray;
    ray.ray.org = {1.5f, 0, -5};
    ray.ray.dir = {0, 0, 1};
    ray.kind = RayKind::kClosest;
    const std::size_t warm_index = cfg.memory.units[0].count;
    RepeatFeed feed(ray, static_cast<int>(warm_index) + 1);
    TniMachine units(memory, cfg, tree, image, feed, false);
    memory.engine().run([&] { return feed.results.size() == warm_index + 1; });
    ASSERT_EQ(feed.results.size(), warm_index + 1);
    // The walk this ray makes in software: its nodes, and its leaves' triangles.
    kd_detail::KdWalk walk;
    ASSERT_TRUE(walk.start(tree, ray.ray));
    int nodes = 0, leaves = 0, triangles = 0, straddling = 0;
    while (walk.next(ray.ray.tmax)) {
      ++nodes;
      const KdNode& n = tree.nodes()[walk.node()];
      const auto step = walk.step(n);
      if (step == kd_detail::KdWalk::Step::kInner) continue;
      if (step == kd_detail::KdWalk::Step::kLeaf) {
        ++leaves;
        for (std::uint32_t k = 0; k < n.triangle_count(); ++k) {
          const std::uint64_t a = image.triangle_address(tree.triangle_indices()[n.first_triangle() + k]);
          straddling += a / 64 != (a + record - 1) / 64;
          ++triangles;
        }
      }
      if (!walk.pop()) break;
    }
    const MachineResult& warm = feed.results[warm_index];
    EXPECT_EQ(static_cast<int>(warm.trv_passes), nodes);
    EXPECT_EQ(static_cast<int>(warm.list_passes), triangles);
    EXPECT_EQ(static_cast<int>(warm.ist_passes), triangles);
    ASSERT_TRUE(warm.hit.hit());
    EXPECT_EQ(warm.hit.triangle, 1u);
    const int hop = 1;
    // Every pass that is not a leaf with triangles is followed by one cycle to the next pass or
    // to the shader; a leaf with triangles by the hop to LIST.
    const int expected = 1 + 8 * nodes + (nodes - leaves) + leaves * hop + triangles * (2 + hop + 36 + hop) + straddling;
    EXPECT_EQ(static_cast<int>(warm.finished - warm.dispatched), expected)
        << nodes << " nodes, " << leaves << " leaves, " << triangles << " triangles, " << straddling << " straddling";
    if (record == 48u) {
      EXPECT_EQ(straddling, 1);  // record 1 spans bytes 48..95
    }
    // Cold, the same ray waits for its lines at every unit; on a second traversal unit (warm
    // L2s, cold TRV L1) in between.
    const auto latency = [&](std::size_t i) { return feed.results[i].finished - feed.results[i].dispatched; };
    EXPECT_GT(latency(0), latency(1));
    EXPECT_GT(latency(1), latency(warm_index));
    EXPECT_TRUE(memory.quiescent());
  }
}

// The TRV passes a ray makes, modelled on its software walk (KdWalk with the machine's stopping
// rules: the closest hit so far for closest-hit rays, the first hit for any-hit rays) and
// docs/sim.md's short stack: the hardware holds the top `size` entries of the walk's stack (a
// push onto a full one drops the oldest); a pop that finds none held is a restart, which
// re-descends from the root or from the push-down node (where the walk last descended with
// nothing on its stack), one pass per ancestor of the popped entry's node below that one,
// and then holds the top `size` entries of what is left. kFullStack holds every entry.
struct WalkCost {
  int nodes = 0, passes = 0, restarts = 0;
};
WalkCost model_walk(const KdTree& tree, const MachineRay& ray, StackRestart kind, std::uint32_t size) {
  std::vector<std::uint32_t> depth(tree.nodes().size(), 0);  // children follow their parents
  for (std::uint32_t i = 0; i < depth.size(); ++i)
    if (!tree.nodes()[i].is_leaf()) depth[i + 1] = depth[tree.nodes()[i].above_child()] = depth[i] + 1;
  WalkCost cost;
  kd_detail::KdWalk walk;
  if (!walk.start(tree, ray.ray)) return cost;
  std::vector<std::uint32_t> stack;  // the walk's entries (their nodes), bottom first
  std::deque<std::uint32_t> held;    // the hardware's short stack: the top of `stack`
  std::uint32_t pushdown = 0;        // the push-down node's depth
  // After next() or pop(): the entries the walk popped, the last of them the node it takes.
  const auto popped = [&] {
    if (static_cast<std::size_t>(walk.depth()) == stack.size()) return;
    EXPECT_EQ(stack[static_cast<std::size_t>(walk.depth())], walk.node()) << "the model lost the walk's stack";
    bool restart = false;
    for (std::size_t k = static_cast<std::size_t>(walk.depth()); k < stack.size(); ++k) {
      if (held.empty()) restart = true;
      else held.pop_back();
    }
    stack.resize(static_cast<std::size_t>(walk.depth()));
    if (!restart) return;
    ++cost.restarts;
    cost.passes += static_cast<int>(depth[walk.node()] - (kind == StackRestart::kRoot ? 0 : pushdown));
    held.assign(stack.end() - static_cast<std::ptrdiff_t>(std::min<std::size_t>(size, stack.size())), stack.end());
  };
  kd_detail::ClosestHitState state(ray.ray);
  const WatertightRay w(ray.ray);
  while (walk.next(ray.kind == RayKind::kClosest ? state.frontier() : ray.ray.tmax)) {
    popped();
    ++cost.nodes, ++cost.passes;
    const std::uint32_t node = walk.node();
    const KdNode& n = tree.nodes()[node];
    const int before = walk.depth();
    const auto step = walk.step(n);
    if (step == kd_detail::KdWalk::Step::kInner) {
      if (walk.depth() > before) {  // the child not taken
        stack.push_back(walk.node() == node + 1 ? n.above_child() : node + 1);
        held.push_back(stack.back());
        if (kind != StackRestart::kFullStack && held.size() > size) held.pop_front();
      }
      if (walk.depth() == 0) pushdown = depth[walk.node()];
      continue;
    }
    if (step == kd_detail::KdWalk::Step::kLeaf) {
      if (ray.kind == RayKind::kClosest) {
        kd_detail::closest_hit_in_leaf(tree, ray.ray, w, node, state);
      } else if (kd_detail::any_hit_in_leaf(tree, ray.ray, w, node)) {
        break;
      }
    }
    if (!walk.pop()) break;
  }
  return cost;
}

// One ray alone through a fresh machine.
MachineResult run_one(const KdTree& tree, const TniConfig& cfg, const MachineRay& ray) {
  MemorySystem memory(cfg.memory);
  const SceneImage image(tree, cfg.ist.triangle_bytes, 0);
  RepeatFeed feed(ray, 1);
  TniMachine units(memory, cfg, tree, image, feed, false);
  memory.engine().run([&] { return feed.results.size() == 1; });
  EXPECT_EQ(feed.results.size(), 1u);
  return feed.results.empty() ? MachineResult{} : feed.results[0];
}

// Rays into a random scene from above: closest-hit and, with tmax 1, any-hit ones.
std::vector<MachineRay> rays_into(std::mt19937_64& rng, int count) {
  std::uniform_real_distribution<float> u(-1.2f, 1.2f);
  std::vector<MachineRay> rays(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < rays.size(); ++i) {
    MachineRay& ray = rays[i];
    ray.ray.org = {u(rng) * 3, u(rng) * 3, 3};
    ray.ray.dir = Vec3f{u(rng), u(rng), 0} - ray.ray.org;
    ray.ray.tmax = i % 2 ? 1.0f : std::numeric_limits<float>::infinity();
    ray.kind = i % 2 ? RayKind::kAny : RayKind::kClosest;
  }
  return rays;
}

// A ray down a deeper tree: TRV passes equal the nodes its walk fetches, shadow and closest.
TEST(TniUnits, OnePassPerNodeTheWalkVisits) {
  std::mt19937_64 rng(11);
  const Prepared p = prepare(testing::random_scene(rng));
  TniConfig cfg;
  cfg.trv.restart = StackRestart::kFullStack;  // no re-descents: passes = nodes
  const std::vector<MachineRay> rays = rays_into(rng, 40);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const MachineResult r = run_one(p.tree, cfg, rays[i]);
    const WalkCost walk = model_walk(p.tree, rays[i], StackRestart::kFullStack, 0);
    EXPECT_EQ(static_cast<int>(r.trv_passes), walk.nodes) << "ray " << i;
    EXPECT_EQ(walk.passes, walk.nodes);
    EXPECT_EQ(r.restarts, 0u);
  }
}

// Short stacks of 1-4 entries: each ray's restarts and TRV passes are the model's, for restarts
// at the root and at the push-down node; restarts happen, and the push-down node saves passes.
TEST(TniUnits, ShortStackRestartsCostTheReDescent) {
  std::mt19937_64 rng(12);
  Scene scene = testing::random_scene(rng);
  while (scene.triangles.size() < 150) scene = testing::random_scene(rng);  // a tree deep enough to restart often
  const Prepared p = prepare(std::move(scene));
  const std::vector<MachineRay> rays = rays_into(rng, 60);
  for (std::uint32_t size = 1; size <= 4; ++size) {
    int passes[2] = {0, 0}, restarts[2] = {0, 0};
    for (StackRestart kind : {StackRestart::kPushdown, StackRestart::kRoot}) {
      TniConfig cfg;
      cfg.trv.restart = kind;
      cfg.trv.short_stack = size;
      for (std::size_t i = 0; i < rays.size(); ++i) {
        const MachineResult r = run_one(p.tree, cfg, rays[i]);
        const WalkCost want = model_walk(p.tree, rays[i], kind, size);
        EXPECT_EQ(static_cast<int>(r.restarts), want.restarts) << to_string(kind) << " stack " << size << " ray " << i;
        EXPECT_EQ(static_cast<int>(r.trv_passes), want.passes) << to_string(kind) << " stack " << size << " ray " << i;
        passes[kind == StackRestart::kRoot] += want.passes;
        restarts[kind == StackRestart::kRoot] += want.restarts;
      }
    }
    std::printf("  stack %u: %d restarts, %d passes (push-down) vs %d (root)\n", size, restarts[0], passes[0], passes[1]);
    EXPECT_GT(restarts[0], 0) << "stack " << size;
    EXPECT_EQ(restarts[0], restarts[1]) << "stack " << size;  // where it restarts does not change when
    EXPECT_LT(passes[0], passes[1]) << "stack " << size << ": the push-down node saves no pass";
  }
}

// --- Frames: exactness --------------------------------------------------------------------

TEST(TniFrame, BuiltinScenesVerifyInEveryLvbMode) {
  for (const char* spec : {"builtin:city", "builtin:cornell"}) {
    const Prepared p = prepare(spec);
    for (LvbMode mode : {LvbMode::kOff, LvbMode::kPaper, LvbMode::kExact}) {
      const FrameResult r = run(p, frame_config(kBuiltinWidth, kBuiltinHeight), mode);
      expect_verified(r, std::string(spec) + " " + to_string(mode));
      EXPECT_EQ(r.primary_rays, kBuiltinWidth * kBuiltinHeight);
    }
  }
}

TEST(TniFrame, SharedScenesVerifyInEveryLvbMode) {
  for (const char* rel : {"bart/kitchen/kitchen_paper.aff", "bart/robots/robots_paper.aff", "stanford-bunny/bunny.aff"}) {
    if (!kSharedKitchen && std::string_view(rel).starts_with("bart/kitchen")) continue;
    LVBRT_REQUIRE_SCENE(path, rel);
    const Prepared p = prepare(path.string());
    for (LvbMode mode : {LvbMode::kOff, LvbMode::kPaper, LvbMode::kExact}) {
      const FrameResult r = run(p, frame_config(kSharedWidth, kSharedHeight), mode);
      expect_verified(r, std::string(rel) + " " + to_string(mode));
      std::printf("  %s %s: all %.4f ms, shadow %.4f ms, %llu shadow + %llu leaf-only rays\n", rel, to_string(mode),
                  r.ms_all(), r.ms_shadow(), (unsigned long long)r.shadow_rays, (unsigned long long)r.leaf_only_rays);
    }
  }
}

TEST(TniFrame, RandomScenesVerifyInEveryLvbModeAndStackKind) {
  std::mt19937_64 rng(2026);
  std::uint64_t culled = 0, leaf_only = 0, restarts = 0;
  for (int i = 0; i < kRandomScenes; ++i) {
    const Prepared p = prepare(testing::random_scene(rng));
    TniConfig cfg = frame_config(24, 18);
    cfg.trv.restart = static_cast<StackRestart>(i % 3);
    cfg.trv.short_stack = 1 + static_cast<std::uint32_t>(i % 4);
    for (LvbMode mode : {LvbMode::kOff, LvbMode::kPaper, LvbMode::kExact}) {
      const FrameResult r = run(p, cfg, mode);
      expect_verified(r, "random scene " + std::to_string(i) + " " + to_string(mode));
      for (const LightCulling& c : r.lights) culled += c.culled;
      leaf_only += r.leaf_only_rays;
      restarts += r.restarts;
    }
  }
  // The scenes exercise what they are there for: culling, leaf-only tests, restarts.
  EXPECT_GT(culled, 0u);
  EXPECT_GT(leaf_only, 0u);
  EXPECT_GT(restarts, 0u);
}

// Reflection and refraction generations (max_depth > 0): the renderer's rays exactly (its own
// spawning rules, lvb/hit_rays.h), every answer verified, in both schedules.
TEST(TniFrame, SecondaryGenerationsAreTheRenderersRays) {
  for (const char* spec : {"builtin:city", "builtin:cornell"}) {
    Prepared p = prepare(spec);
    p.scene.camera.width = kSecondaryWidth, p.scene.camera.height = kSecondaryHeight;
    RenderOptions ro;
    ro.max_depth = 3;
    const RenderResult render = lvbrt::render(p.scene, p.tree, ro);
    for (Schedule schedule : {Schedule::kTwoPass, Schedule::kInterleaved}) {
      TniConfig cfg = frame_config(kSecondaryWidth, kSecondaryHeight);
      cfg.frame.max_depth = 3;
      cfg.frame.schedule = schedule;
      cfg.frame.skip_backfacing_lights = true;  // the renderer's shadow rays, too
      const FrameResult r = run(p, cfg, LvbMode::kOff);
      SCOPED_TRACE(std::string(spec) + " " + to_string(schedule));
      expect_verified(r, "secondary");
      EXPECT_EQ(r.secondary_rays, render.stats.reflection_rays + render.stats.refraction_rays);
      EXPECT_EQ(r.secondary_hits, render.stats.reflection_hits + render.stats.refraction_hits);
      std::uint64_t traced = 0;
      for (const LightStats& l : render.stats.lights) traced += l.traced;
      EXPECT_EQ(r.shadow_rays, traced);
      if (schedule == Schedule::kTwoPass) {
        EXPECT_GE(r.passes.size(), 3u);  // primary, generations, shadow
      }
    }
    EXPECT_GT(render.stats.reflection_rays, 0u) << spec;
  }
}

// --- Frames: conservation, determinism, skip equivalence ----------------------------------

TEST(TniFrame, SmallestQueuesAndBuffersNeitherLoseRaysNorDeadlock) {
  std::mt19937_64 rng(7);
  const Prepared p = prepare("builtin:city");
  for (int i = 0; i < kSmallConfigurations; ++i) {
    TniConfig cfg = frame_config(16, 9);
    cfg.trv.ray_slots = 1 + static_cast<std::uint32_t>(rng() % 3);
    for (UnitTypeMemory& u : cfg.memory.units) {
      u.count = 1 + static_cast<std::uint32_t>(rng() % 3);
      u.l1.rab_rows = 1 + static_cast<std::uint32_t>(rng() % 2);
      u.l1.rays_per_row = 1 + static_cast<std::uint32_t>(rng() % 2);
      u.l2.mshrs = 1 + static_cast<std::uint32_t>(rng() % 2);
      u.l2.mshr_merge = 1 + static_cast<std::uint32_t>(rng() % 2);
    }
    cfg.memory.dram.sched_queue = 1 + static_cast<std::uint32_t>(rng() % 2);
    cfg.memory.dram.channels = 1 + static_cast<std::uint32_t>(rng() % 2);
    cfg.memory.hop_latency = 1 + static_cast<std::uint32_t>(rng() % 3);
    cfg.dispatcher.latency = 1 + static_cast<std::uint32_t>(rng() % 3);
    cfg.frame.schedule = i % 2 ? Schedule::kInterleaved : Schedule::kTwoPass;
    SCOPED_TRACE(i);
    const FrameResult r = run(p, cfg, i % 3 == 0 ? LvbMode::kExact : LvbMode::kOff);
    expect_verified(r, "small configuration");
    // Every ray dispatched came back once, and the shader saw them all.
    const std::uint64_t rays = r.primary_rays + r.secondary_rays + r.shadow_rays + r.leaf_only_rays;
    EXPECT_EQ(r.stats["rays"]["dispatched"].get<std::uint64_t>(), rays);
    EXPECT_EQ(r.stats["rays"]["finished"], r.stats["rays"]["dispatched"]);
  }
}

TEST(TniFrame, RunsAreDeterministicAndNoSkipGivesTheSameFrame) {
  const Prepared p = prepare("builtin:city");
  for (Schedule schedule : {Schedule::kTwoPass, Schedule::kInterleaved}) {
    TniConfig cfg = frame_config(24, 14);
    cfg.frame.schedule = schedule;
    const nlohmann::json a = to_json(run(p, cfg, LvbMode::kExact, false));
    const nlohmann::json b = to_json(run(p, cfg, LvbMode::kExact, false));
    cfg.memory.skip_idle = false;
    const nlohmann::json c = to_json(run(p, cfg, LvbMode::kExact, false));
    const auto without_host = [](nlohmann::json j) {
      j.erase("host");
      return j;
    };
    EXPECT_EQ(without_host(a), without_host(b)) << to_string(schedule);
    EXPECT_EQ(without_host(a), without_host(c)) << to_string(schedule);
    EXPECT_GT(a["cycles"]["all"].get<std::uint64_t>(), 0u);
  }
}

// The units' lookups, recorded with their cycles and replayed by the trace front end through
// a fresh memory system, meet the same cache states: the same counts at every cache.
TEST(TniFrame, RecordedTraceReplaysToTheSameCacheStatistics) {
  const Prepared p = prepare("builtin:city");
  const TniConfig cfg = frame_config(32, 18);
  std::vector<TraceEntry> trace;
  FrameOptions o;
  o.trace = &trace;
  const FrameResult live = simulate_frame(p.scene, p.tree, &p.bits, cfg, o);
  ASSERT_GT(trace.size(), 1000u);
  const ReplayRun replay = run_replay(cfg.memory, trace);
  for (const char* level : {"l1", "l2"})
    for (const char* type : {"trv", "list", "ist"})
      for (const char* counter : {"accesses", "hits", "misses", "merged_misses"}) {
        SCOPED_TRACE(std::string(level) + "." + type + "." + counter);
        EXPECT_EQ(replay.stats[level][type][counter], live.stats[level][type][counter]);
      }
  EXPECT_EQ(replay.stats["dram"]["ch0"]["reads"], live.stats["dram"]["ch0"]["reads"]);
}

// --- The Shadow Culling Unit --------------------------------------------------------------

TEST(TniFrame, CullingCountsEqualTheRenderersAndLvbNeverTracesMore) {
  std::vector<std::string> specs = {"builtin:city"};
  const std::filesystem::path bunny = testing::scenes_root() / "stanford-bunny/bunny.aff";
  if (std::filesystem::exists(bunny)) specs.push_back(bunny.string());  // its floor culls a third of the tests
  // Random soups: lights among the triangles, so culled tests behind the surface occur.
  for (int i = 0; i < 4; ++i) specs.push_back("random " + std::to_string(i));
  std::mt19937_64 rng(5);
  std::uint64_t culled_behind = 0;  // culled tests of lights behind the surface (a ray each in exact mode)
  for (const std::string& spec : specs) {
    const bool soup = spec.starts_with("random");
    Prepared p = soup ? prepare(testing::random_scene(rng)) : prepare(spec);
    // The soups keep 40x24 everywhere (smaller frames of them cull nothing; they are cheap).
    const std::uint32_t w = soup ? 40 : kCullingWidth, h = soup ? 24 : kCullingHeight;
    TniConfig cfg = frame_config(w, h);
    cfg.frame.skip_backfacing_lights = true;  // the renderer traces no ray for a light behind the surface
    p.scene.camera.width = w, p.scene.camera.height = h;
    const FrameResult off = run(p, cfg, LvbMode::kOff, false);
    std::uint64_t culled_all = 0;
    for (LvbMode mode : {LvbMode::kPaper, LvbMode::kExact}) {
      SCOPED_TRACE(spec + " " + to_string(mode));
      // The paper's convention (a ray for every light, behind the surface too) only for exact
      // mode, where every test is a ray: shadow + leaf-only rays = every test; on the random
      // soups, where culled tests behind the surface occur (and which are cheap under ASan).
      for (bool skip : {true, false}) {
        if (!skip && (mode == LvbMode::kPaper || !soup)) continue;
        cfg.frame.skip_backfacing_lights = skip;
        const FrameResult on = run(p, cfg, mode, false);
        std::uint64_t culled = 0, culled_facing = 0, tests = 0;
        for (const LightCulling& l : on.lights) culled += l.culled, culled_facing += l.culled_facing, tests += l.tests;
        EXPECT_LE(on.shadow_rays, skip ? off.shadow_rays : tests);
        EXPECT_EQ(on.shadow_rays + on.leaf_only_rays + (mode == LvbMode::kPaper ? culled_facing : 0),
                  skip ? off.shadow_rays : tests);
        if (skip) {
          EXPECT_EQ(culled, culled_facing) << "a light behind the surface was tested";
        } else {
          culled_behind += culled - culled_facing;
        }
        // The renderer's own counts: culled_facing is what it culls, whichever convention.
        RenderOptions ro;
        ro.max_depth = 0;
        const LvbShadowPolicy policy(p.tree, p.bits, mode, false);
        const RenderResult render = lvbrt::render(p.scene, p.tree, ro, policy);
        const std::vector<LvbLightCounts> counts = policy.counts();
        for (std::size_t l = 0; l < on.lights.size(); ++l) {
          EXPECT_EQ(on.lights[l].culled_facing, counts[l].culled) << "skip " << skip << " light " << l;
          EXPECT_EQ(on.lights[l].tests, render.stats.lights[l].tests) << "skip " << skip << " light " << l;
          EXPECT_EQ(on.lights[l].facing_away, render.stats.lights[l].facing_away) << "skip " << skip << " light " << l;
        }
        culled_all += culled;
      }
    }
    if (spec != "builtin:city") {
      EXPECT_GT(culled_all, 0u) << spec;
    }
  }
  EXPECT_GT(culled_behind, 0u) << "no culled test behind the surface: culled_facing's rule checked nothing";
}

}  // namespace
}  // namespace lvbrt::sim
