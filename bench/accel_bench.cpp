// kd-tree vs Embree 3 micro-benchmarks (issue 3): build time and Mrays/s for camera rays,
// shadow rays to the lights and random segments, on the same triangles, rays and threads.
// Each benchmark runs ours and Embree in every iteration, so the `ratio` counter (ours
// speed / Embree speed) comes from one run; the reported time is ours.
// Run: build/bench/lvbrt_bench_accel [--benchmark_filter=kitchen] [--benchmark_repetitions=3]
// The full-size comparison is `lvbrt bench accel SCENE --width 1920 --height 1080`.
// Scenes come from $LVBRT_SCENES (default ../shared/scenes beside the project).

#include <benchmark/benchmark.h>
#include <tbb/info.h>

#include <optional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench_scenes.h"
#include "lvbrt/accel/embree_scene.h"
#include "lvbrt/accel/kdtree.h"
#include "lvbrt/accel/kdtree_config.h"
#include "lvbrt/base/stopwatch.h"
#include "lvbrt/io/scene_loader.h"
#include "lvbrt/render/ray_sets.h"
#include "lvbrt/scene/scene.h"

namespace {

using namespace lvbrt;

// Smaller than the CLI's 1920x1080 so that one iteration stays short.
constexpr int kWidth = 960;
constexpr int kHeight = 540;
constexpr std::size_t kRandomRays = 1 << 18;

/// A scene with both structures built once and the three ray sets, shared by the benchmarks.
struct Workload {
  std::vector<TriangleVertices> triangles;
  KdTree tree;
  std::unique_ptr<EmbreeScene> embree;
  std::vector<Ray> camera, shadow, random;
};

const Workload* workload(benchmark::State& state, const std::string& spec) {
  static std::map<std::string, std::unique_ptr<Workload>> cache;
  if (auto it = cache.find(spec); it != cache.end()) return it->second.get();
  const std::optional<std::string> path = bench::scene_path(state, spec);
  if (!path) return nullptr;
  Diagnostics diag;
  const Scene scene = snapshot(load_scene(*path, {}, diag), 0);
  auto w = std::make_unique<Workload>();
  w->triangles = scene.triangle_vertices();
  w->tree = KdTree::build(w->triangles, kdtree_preset("default"));
  w->embree = std::make_unique<EmbreeScene>(w->triangles);
  w->camera = camera_rays(scene.camera, kWidth, kHeight);
  std::vector<RayHit> hits(w->camera.size());
  w->tree.intersect(w->camera, hits);
  w->shadow = shadow_rays(w->camera, hits, scene.lights);
  w->random = random_rays(scene.bounds(), kRandomRays, 1);
  return cache.emplace(spec, std::move(w)).first->second.get();
}

/// Times `ours` and `peer` once per iteration; reports ours as the time and the ratio of
/// speeds (peer seconds / our seconds, summed over the iterations) as a counter.
template <class Ours, class Peer>
void paired(benchmark::State& state, double items, Ours&& ours, Peer&& peer) {
  double ours_seconds = 0, peer_seconds = 0;
  for (auto _ : state) {
    Stopwatch ours_clock;
    ours();
    const double t = ours_clock.seconds();
    state.SetIterationTime(t);
    ours_seconds += t;
    Stopwatch peer_clock;
    peer();
    peer_seconds += peer_clock.seconds();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["threads"] = tbb::info::default_concurrency();
  if (items > 0) {
    state.counters["kd_Mrays/s"] = items * n / ours_seconds / 1e6;
    state.counters["embree_Mrays/s"] = items * n / peer_seconds / 1e6;
  } else {
    state.counters["embree_s"] = peer_seconds / n;
  }
  state.counters["ratio"] = peer_seconds / ours_seconds;
}

void build(benchmark::State& state, const std::string& spec, const std::string& preset) {
  const Workload* w = workload(state, spec);
  if (!w) return;
  const KdTreeConfig config = kdtree_preset(preset);
  std::size_t leaves = 0;
  paired(
      state, 0,
      [&] {
        const KdTree tree = KdTree::build(w->triangles, config);
        leaves = tree.stats().leaves;
      },
      [&] { benchmark::DoNotOptimize(EmbreeScene(w->triangles).build_seconds()); });
  state.counters["leaves"] = static_cast<double>(leaves);
}

enum class Rays { camera, shadow, random };

void trace(benchmark::State& state, const std::string& spec, Rays kind) {
  const Workload* w = workload(state, spec);
  if (!w) return;
  if (kind == Rays::shadow) {
    std::vector<std::uint8_t> blocked(w->shadow.size());
    paired(
        state, static_cast<double>(w->shadow.size()), [&] { w->tree.occluded(w->shadow, blocked); },
        [&] { w->embree->occluded(w->shadow, blocked); });
    return;
  }
  const std::vector<Ray>& rays = kind == Rays::camera ? w->camera : w->random;
  std::vector<RayHit> hits(rays.size());
  paired(
      state, static_cast<double>(rays.size()), [&] { w->tree.intersect(rays, hits); },
      [&] { w->embree->intersect(rays, hits); });
}

void register_all() {
  const char* scenes[][2] = {{"kitchen", "bart/kitchen/kitchen.aff"},
                             {"robots_paper", "bart/robots/robots_paper.aff"},
                             {"bunny_aff", "stanford-bunny/bunny.aff"},
                             {"city", "builtin:city"}};
  for (const auto& [name, spec] : scenes) {
    const std::string s = spec;
    const std::string n = name;
    for (const char* preset : {"default", "paper"})
      benchmark::RegisterBenchmark(("build/" + n + "/" + preset).c_str(), build, s, std::string(preset))
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
    const std::pair<const char*, Rays> kinds[] = {{"camera", Rays::camera}, {"shadow", Rays::shadow}, {"random", Rays::random}};
    for (const auto& [kind_name, kind] : kinds)
      benchmark::RegisterBenchmark((std::string(kind_name) + "/" + n).c_str(), trace, s, kind)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
