// Scene loading time (issue target: kitchen and robots_paper each under 0.5 s on 2 cores).
// Run: build/bench/lvbrt_bench_load [--benchmark_repetitions=5]
// Scenes come from $LVBRT_SCENES (default ../shared/scenes beside the project).

#include <benchmark/benchmark.h>

#include <optional>

#include "bench_scenes.h"
#include "lvbrt/io/scene_loader.h"
#include "lvbrt/scene/scene.h"

namespace {

void load(benchmark::State& state, const std::string& spec) {
  const std::optional<std::string> path = lvbrt::bench::scene_path(state, spec);
  if (!path) return;
  std::uint64_t triangles = 0;
  for (auto _ : state) {
    lvbrt::Diagnostics diag;
    const lvbrt::SceneDescription d = lvbrt::load_scene(*path, {}, diag);
    const lvbrt::Scene s = lvbrt::snapshot(d, 0);
    triangles = s.triangles.size();
    benchmark::DoNotOptimize(s.positions.data());
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["Mtri/s"] = benchmark::Counter(static_cast<double>(triangles) * state.iterations() / 1e6,
                                                benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(load, kitchen, std::string("bart/kitchen/kitchen.aff"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(load, robots_paper, std::string("bart/robots/robots_paper.aff"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(load, bunny_aff, std::string("stanford-bunny/bunny.aff"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(load, bun_zipper_ply, std::string("stanford-bunny/bun_zipper.ply"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(load, builtin_city, std::string("builtin:city"))->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
