// `lvbrt bench lvb SCENE`: the shadow pass with LVB culling off, paper and exact, and with the
// per-triangle visibility classes and the shadow cache (alone and combined) on both engines,
// against Embree's rtcOccluded1, on the shadow tests a render makes, in one run (issues 5 and 20). Each pass
// works as the renderer's shadow phase does: per chunk of consecutive tests (about a tile's),
// decide, gather the rays to trace, trace them with one batch call of the engine.

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "build_info.h"
#include "cli_common.h"
#include "cli_outputs.h"
#include "commands.h"
#include "kd_options.h"
#include "lvb_options.h"
#include "lvbrt/accel/embree_scene.h"
#include "lvbrt/base/stopwatch.h"
#include "lvbrt/lvb/lvb_builder.h"
#include "lvbrt/base/host_memory.h"
#include "lvbrt/render/class_shadow_policy.h"
#include "lvbrt/render/lvb_shadow_policy.h"
#include "lvbrt/render/ray_engine.h"
#include "lvbrt/render/shadow_cache.h"
#include "lvbrt/render/shadow_workload.h"
#include "lvbrt/visibility/triangle_classes.h"
#include "progress.h"

namespace lvbrt::cli {
namespace {

struct BenchLvbArgs {
  SceneArgs scene;
  KdArgs kd;
  std::string bounds = kDefaultLvbBounds;
  std::string test = kDefaultLvbTest;
  int max_depth = 0;
  int threads = 0;
  int repeats = 3;
  int classes_depth = ClassOptions{}.max_depth;
  int cache_grid = ShadowCacheOptions{}.grid;
  int cache_batch = ShadowCacheOptions{}.batch;
  bool no_classes = false;
  bool json = false;
};

/// One timed way of answering the shadow tests: run() answers every test once, into answers.
struct Pass {
  std::string name;
  std::size_t rays = 0;  ///< full shadow rays traced
  std::function<void()> run;
  std::vector<std::uint8_t> answers;  ///< 1: blocked
  double seconds = 1e300;             ///< best of the repeats
  const ShadowCachePolicy* cache = nullptr;  ///< shadow cache passes: the policy, for its hits
  std::uint64_t cache_hits = 0;              ///< ... per repeat
  std::size_t differences = 0;               ///< ... answers other than the kd-tree's full rays
};

// About the shadow tests of one 16x16 tile with a few lights.
constexpr std::size_t kChunk = 1024;

/// Per-thread buffers of a chunk: the rays handed to the engine, their lights and the answers.
struct ChunkScratch {
  std::vector<Ray> rays;
  std::vector<std::uint32_t> lights;
  std::vector<std::uint8_t> blocked;
  std::vector<std::uint32_t> slots;  // test index (in the chunk) of each gathered ray
};

// A pass that answers the tests chunk by chunk (fixed chunks of kChunk, taken in parallel),
// each chunk as a tile of the renderer: `decide(i, ray)` answers test i as a shadow policy
// does (kTrace: trace `ray`); the rays to trace go to `engine` in one batch per chunk, through
// `tracer` where it traces them itself (the shadow cache, which starts each chunk empty, as
// each tile). Everything it refers to must outlive it.
template <class Engine, class Decide, class Tracer = TraceAllShadows>
Pass make_pass(std::string name, std::size_t rays, const std::vector<ShadowTest>& tests, const Engine& engine,
               Decide decide, const Tracer& tracer = {}) {
  Pass p;
  p.name = std::move(name);
  p.rays = rays;
  p.answers.assign(tests.size(), 0);
  auto scratch = std::make_shared<tbb::enumerable_thread_specific<ChunkScratch>>();
  // The Pass is moved into its list; its answers' buffer is not.
  p.run = [&tests, &engine, &tracer, decide, scratch, out = p.answers.data()] {
    const std::size_t n = tests.size(), chunks = (n + kChunk - 1) / kChunk;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks), [&](const tbb::blocked_range<std::size_t>& range) {
      ChunkScratch& s = scratch->local();
      for (std::size_t c = range.begin(); c < range.end(); ++c) {
        const std::size_t begin = c * kChunk, end = std::min(n, begin + kChunk);
        begin_shadow_tile(tracer);
        s.rays.clear();
        s.lights.clear();
        s.slots.clear();
        Ray ray;
        for (std::size_t i = begin; i < end; ++i) {
          const ShadowDecision d = decide(i, ray);
          if (d == ShadowDecision::kTrace) {
            s.rays.push_back(ray);
            s.lights.push_back(tests[i].query.light);
            s.slots.push_back(static_cast<std::uint32_t>(i - begin));
          } else {
            out[i] = d == ShadowDecision::kOccluded ? 1 : 0;
          }
        }
        s.blocked.resize(s.rays.size());
        trace_shadow_batch(engine, tracer, std::span<const Ray>(s.rays), std::span<const std::uint32_t>(s.lights),
                           std::span<std::uint8_t>(s.blocked));
        for (std::size_t j = 0; j < s.slots.size(); ++j) out[begin + s.slots[j]] = s.blocked[j] != kShadowClear;
      }
    });
  };
  return p;
}

// Runs every pass `repeats` times, round-robin (pass 1, 2, ..., then again), so that a load
// that changes during the benchmark (the machine is shared) reaches every pass alike; keeps
// each pass's best time.
void time_passes(std::vector<Pass>& passes, int repeats, Progress& progress) {
  std::uint64_t done = 0;
  const std::uint64_t steps = passes.size() * static_cast<std::uint64_t>(repeats);
  for (int r = 0; r < repeats; ++r)
    for (Pass& p : passes) {
      Stopwatch clock;
      p.run();
      p.seconds = std::min(p.seconds, clock.seconds());
      progress.update(++done, steps);
    }
  progress.finish();
}

std::size_t count_differences(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return n;
}

void run_passes(const BenchLvbArgs& args, const Scene& scene, const LvbOptions& lvb, const KdTreeConfig& config, int threads);

void run_bench_lvb(const BenchLvbArgs& args) {
  const LvbOptions lvb{parse_lvb_bounds(args.bounds), LvbMethod::kHierarchical, parse_blocker_test(args.test)};
  const KdTreeConfig config = kd_config(args.kd);  // an unknown preset fails before loading
  WorkerThreads workers(args.threads);
  const LoadedScene loaded = load(args.scene);
  workers.run([&] { run_passes(args, loaded.scene, lvb, config, workers.count()); });
}

void run_passes(const BenchLvbArgs& args, const Scene& scene, const LvbOptions& lvb, const KdTreeConfig& config, int threads) {
  const LvbBounds bounds = lvb.bounds;
  const std::vector<TriangleVertices> triangles = scene.triangle_vertices();
  const KdTree tree = KdTree::build(triangles, config);
  const LvbResult bits = compute_lvb(tree, scene.light_positions(), lvb);
  const EmbreeScene embree(triangles, threads);

  RenderOptions options;
  options.max_depth = args.max_depth;
  const std::vector<ShadowTest> tests = record_shadow_tests(scene, tree, options);
  std::size_t bit_one = 0;  // the tests LVB still traces in full
  for (const ShadowTest& t : tests) bit_one += bits.table.bit(t.query.leaf, t.query.light) ? 1 : 0;
  const std::size_t n = tests.size();
  const std::vector<Vec3f> lights = scene.light_positions_float();
  ClassOptions class_options;
  class_options.max_depth = args.classes_depth;
  const ClassResult classes = args.no_classes ? ClassResult{} : compute_triangle_classes(tree, lights, class_options);
  const ClassShadowPolicy class_policy(classes.table, nullptr);
  std::size_t class_traced = 0;  // the tests the classes leave to a ray
  for (const ShadowTest& t : tests)
    class_traced += args.no_classes || classes.table.lookup(t.query.triangle, t.query.light, t.query.u, t.query.v) == ShadowClass::kTest;
  const auto by_classes = [&](std::size_t i, Ray& ray) {
    ray = tests[i].ray;
    return class_policy.decide(tests[i].query, ray);
  };

  const KdTreeEngine kd(tree);
  const EmbreeEngine embree_engine(embree);
  const auto trace_all = [&](std::size_t i, Ray& ray) {
    ray = tests[i].ray;
    return ShadowDecision::kTrace;
  };
  const auto trace_bit_one = [&](std::size_t i, Ray& ray) {
    ray = tests[i].ray;
    return bits.table.bit(tests[i].query.leaf, tests[i].query.light) ? ShadowDecision::kTrace : ShadowDecision::kLit;
  };
  const auto by_policy = [&](const auto& policy) {
    return [&tests, &policy](std::size_t i, Ray& ray) {
      ray = tests[i].ray;
      return policy.decide(tests[i].query, ray);
    };
  };
  const LvbShadowPolicy paper_policy(tree, bits.table, LvbMode::kPaper, /*verify=*/false);
  const LvbShadowPolicy exact_policy(tree, bits.table, LvbMode::kExact, /*verify=*/false);
  // The shadow cache, alone and after the classes, on both engines: one policy per pass;
  // every chunk starts with an empty cache, so each repeat has the same hits.
  ShadowCacheOptions cache_options;
  cache_options.grid = args.cache_grid;
  cache_options.batch = args.cache_batch;
  const ShadowCachePolicy cache_kd(triangles, scene.lights.size(), cache_options);
  const ShadowCachePolicy cache_embree(triangles, scene.lights.size(), cache_options);
  const ShadowCachePolicy classes_cache_kd(triangles, scene.lights.size(), cache_options, &class_policy);
  const ShadowCachePolicy classes_cache_embree(triangles, scene.lights.size(), cache_options, &class_policy);

  std::vector<Pass> passes;
  passes.push_back(make_pass("kd-tree, LVB off", n, tests, kd, trace_all));
  passes.push_back(make_pass("kd-tree, LVB paper", bit_one, tests, kd, by_policy(paper_policy)));
  passes.push_back(make_pass("kd-tree, LVB exact", bit_one, tests, kd, by_policy(exact_policy)));
  passes.push_back(make_pass("Embree, all rays", n, tests, embree_engine, trace_all));
  passes.push_back(make_pass("Embree, bit-1 rays", bit_one, tests, embree_engine, trace_bit_one));
  if (!args.no_classes) {
    passes.push_back(make_pass("kd-tree, classes", class_traced, tests, kd, by_classes));
    passes.push_back(make_pass("Embree, classes", class_traced, tests, embree_engine, by_classes));
  }
  const auto with_cache = [&](const char* name, const auto& engine, const ShadowCachePolicy& policy, std::size_t left) {
    passes.push_back(make_pass(name, left, tests, engine, by_policy(policy), policy));
    passes.back().cache = &policy;
  };
  with_cache("kd-tree, cache", kd, cache_kd, n);
  with_cache("Embree, cache", embree_engine, cache_embree, n);
  if (!args.no_classes) {
    with_cache("kd-tree, classes+cache", kd, classes_cache_kd, class_traced);
    with_cache("Embree, classes+cache", embree_engine, classes_cache_embree, class_traced);
  }
  Progress progress("bench lvb");
  time_passes(passes, args.repeats, progress);

  const std::vector<std::uint8_t>& off = passes[0].answers;
  const std::size_t paper_wrong = count_differences(off, passes[1].answers);
  // Conservative bits keep exact mode exact; a study test's bits need not (they are counted).
  const std::size_t exact_wrong = count_differences(off, passes[2].answers);
  if (safe_for_rendering(lvb.test) && exact_wrong != 0)
    throw std::runtime_error("bench lvb: exact mode disagreed with the full shadow rays");
  const std::size_t embree_differences = count_differences(off, passes[3].answers);
  if (!args.no_classes && count_differences(off, passes[5].answers) != 0)
    throw std::runtime_error("bench lvb: the visibility classes disagreed with the full shadow rays (a bug)");
  std::size_t occluded = 0;
  for (const std::uint8_t a : off) occluded += a;
  for (Pass& p : passes) {
    if (!p.cache) continue;
    std::uint64_t hits = 0;
    for (const CacheLightCounts& c : p.cache->counts()) hits += c.hits;
    p.cache_hits = hits / static_cast<std::uint64_t>(args.repeats);
    p.rays -= p.cache_hits;
    p.differences = count_differences(off, p.answers);
    // The kd-tree is exact, and so is a cache hit: its answers must be the full rays'.
    if (p.name.starts_with("kd-tree") && p.differences != 0)
      throw std::runtime_error("bench lvb: " + p.name + " disagreed with the full shadow rays (a bug)");
  }

  const double base = passes[0].seconds, peer = passes[3].seconds;
  const double culled = n ? 1.0 - double(bit_one) / double(n) : 0.0;
  if (args.json) {
    nlohmann::json j = json_document("lvbrt.bench.lvb", 1);
    j.update({{"scene", scene.source}, {"threads", threads}, {"kd_preset", args.kd.preset},
              {"lvb_bounds", to_string(bounds)}, {"max_depth", args.max_depth}, {"leaves", tree.leaves().size()},
              {"shadow_tests", n}, {"culled_share", culled}, {"paper_wrong_culls", paper_wrong},
              {"exact_wrong_culls", exact_wrong},
              {"embree_disagreements", embree_differences}, {"occluded_share", n ? double(occluded) / double(n) : 0.0},
              {"repeats", args.repeats}, {"host", host_json()},
              {"classes", args.no_classes ? nlohmann::json(nullptr)
                                          : nlohmann::json{{"depth", args.classes_depth},
                                                           {"preprocess_seconds", classes.seconds},
                                                           {"memory_bytes", classes.table.memory_bytes()},
                                                           {"decided_share", n ? 1.0 - double(class_traced) / double(n) : 0.0}}}});
    add_lvb_test_json(j, lvb.test);
    j["cache"] = {{"grid", cache_options.grid}, {"cells_per_light", ShadowCache::cells_for(cache_options.grid)},
                  {"batch", cache_options.batch}};
    for (const Pass& p : passes) {
      nlohmann::json row = {{"name", p.name}, {"rays_traced", p.rays}, {"seconds", p.seconds},
                            {"speedup_over_lvb_off", p.seconds > 0 ? base / p.seconds : 0.0},
                            {"speedup_over_embree_all", p.seconds > 0 ? peer / p.seconds : 0.0}};
      if (p.cache) {
        row["cache_hits"] = p.cache_hits;
        row["cache_hit_share"] = p.rays + p.cache_hits ? double(p.cache_hits) / double(p.rays + p.cache_hits) : 0.0;
        row["answers_differing_from_lvb_off"] = p.differences;
      }
      j["passes"].push_back(row);
    }
    write_stdout(j.dump(2) + '\n');
    return;
  }
  std::printf("%s: %s (hits facing a light, max depth %d), %s, kd preset '%s' (%zu leaves), %s bounds%s, %s\n",
              scene.source.c_str(), count_of(n, "shadow test").c_str(), args.max_depth,
              count_of(scene.lights.size(), "light").c_str(), args.kd.preset.c_str(), tree.leaves().size(),
              to_string(bounds), lvb_test_note(lvb.test).c_str(), count_of(static_cast<std::uint64_t>(threads), "thread").c_str());
  std::printf("LVB culls %.2f%% of the tests; paper mode answered %zu wrongly, exact mode %zu; Embree disagreed with the kd-tree on %zu\n",
              100 * culled, paper_wrong, exact_wrong, embree_differences);
  if (!args.no_classes)
    std::printf("The visibility classes (depth %d, %.3f s, %s) decide %.2f%% of the tests without a ray, all as the full rays do\n",
              args.classes_depth, classes.seconds, memory_text(classes.table.memory_bytes()).c_str(),
              n ? 100.0 * (1.0 - double(class_traced) / double(n)) : 0.0);
  std::printf("The shadow cache (grid %d: %s per light, batches of up to %d rays) answers a test left to a ray when "
              "its cell's last occluder blocks it, exactly; %.2f%% of the tests are occluded\n",
              cache_options.grid, count_of(ShadowCache::cells_for(cache_options.grid), "cell").c_str(), cache_options.batch,
              n ? 100.0 * double(occluded) / double(n) : 0.0);
  std::printf("%-24s %12s %10s %10s %12s %11s\n", "", "full rays", "time", "vs off", "vs Embree", "cache hits");
  for (const Pass& p : passes) {
    std::printf("%-24s %12zu %8.3f s %9.2fx %11.2fx", p.name.c_str(), p.rays, p.seconds, base / p.seconds, peer / p.seconds);
    if (p.cache)
      std::printf(" %10.2f%%", p.rays + p.cache_hits ? 100.0 * double(p.cache_hits) / double(p.rays + p.cache_hits) : 0.0);
    std::printf("\n");
  }
  std::printf("cache hits: share of the tests left to a ray (by the classes, or all) answered by the cache\n");
  std::printf("vs X = X's time / this time (> 1: faster); best of %d runs each, the passes taking turns\n", args.repeats);
}

}  // namespace

void register_bench_lvb(CLI::App& bench) {
  auto args = std::make_shared<BenchLvbArgs>();
  CLI::App* cmd = bench.add_subcommand("lvb", "Shadow pass with LVB off, paper and exact, the visibility classes and the shadow cache vs Embree rtcOccluded1, same tests, same threads");
  add_scene_options(*cmd, args->scene);
  add_kd_options(*cmd, args->kd);
  cmd->add_option("--lvb-bounds", args->bounds, "Leaf box for the bits: cell or tight")
      ->check(CLI::IsMember({"cell", "tight"}))->capture_default_str();
  add_lvb_test_option(*cmd, args->test);
  cmd->add_option("--max-depth", args->max_depth, "Bounces whose hits also make shadow tests (0: primary only, as in the paper)")
      ->check(CLI::Range(0, 64))->capture_default_str();
  cmd->add_option("--threads", args->threads, "Worker threads, used as given (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_option("--classes-depth", args->classes_depth, "Subdivision levels of the visibility classes' passes")
      ->check(CLI::Range(0, 12))->capture_default_str();
  cmd->add_option("--cache-grid", args->cache_grid,
                  "Shadow cache passes: cells per cube-face edge of each light's direction grid (0: the last occluder only)")
      ->check(CLI::Range(0, kMaxShadowCacheGrid))->capture_default_str();
  cmd->add_option("--cache-batch", args->cache_batch,
                  "Shadow cache passes: the most rays per engine call (each chunk starts at one and doubles)")
      ->check(CLI::Range(1, 1024))->capture_default_str();
  cmd->add_flag("--no-classes", args->no_classes, "Leave out the visibility classes' passes (their preprocess is slow where lights are far)");
  cmd->add_option("--repeats", args->repeats, "Runs per measurement; the best is reported")->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_flag("--json", args->json, "Print JSON on stdout");
  cmd->callback([args] { run_bench_lvb(*args); });
}

}  // namespace lvbrt::cli
