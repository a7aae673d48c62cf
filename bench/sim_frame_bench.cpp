// Host speed of the simulated T&I engine on whole frames (issue 19): simulated core cycles,
// rays and unit passes per host second, for kitchen_paper (the Table 6 calibration scene) at a
// reduced resolution, with the default configuration (64 rays per traversal unit, the machine
// IST-bound) and the Table 6 one (7 rays per unit, latency-bound), LVB off and paper.
// Run: build/bench/lvbrt_bench_sim_frame --benchmark_counters_tabular=true
// The frame-time targets themselves (a 1920x1080 kitchen_paper frame within 2 minutes on one
// core; Table 6 within 10 minutes on 2 cores) are measured with the commands in
// docs/BENCHMARKS.md ("Simulated frames").

#include <benchmark/benchmark.h>

#include "bench_scenes.h"
#include "lvbrt/io/scene_loader.h"
#include "lvbrt/lvb/lvb_builder.h"
#include "lvbrt/sim/units/tni_frame.h"

namespace {

using namespace lvbrt;

struct Prepared {
  Scene scene;
  KdTree tree;
  LvbTable bits;
};

const Prepared* kitchen(benchmark::State& state) {
  static std::unique_ptr<Prepared> cached;
  if (!cached) {
    const auto path = bench::scene_path(state, "bart/kitchen/kitchen_paper.aff");
    if (!path) return nullptr;
    Diagnostics diag;
    cached = std::make_unique<Prepared>();
    cached->scene = snapshot(load_scene(*path, {}, diag), 0);
    cached->tree = KdTree::build(cached->scene.triangle_vertices(), kdtree_preset("paper"));
    cached->bits = compute_lvb(cached->tree, cached->scene.light_positions(), {LvbBounds::kTight, LvbMethod::kHierarchical}).table;
  }
  return cached.get();
}

void frame(benchmark::State& state, std::uint32_t ray_slots, LvbMode mode) {
  const Prepared* p = kitchen(state);
  if (!p) return;
  sim::TniConfig config;
  config.frame.width = 240;
  config.frame.height = 135;
  config.trv.ray_slots = ray_slots;
  sim::FrameOptions options;
  options.lvb = mode;
  double cycles = 0, rays = 0, passes = 0;
  for (auto _ : state) {
    const sim::FrameResult r = sim::simulate_frame(p->scene, p->tree, &p->bits, config, options);
    cycles += static_cast<double>(r.all_cycles);
    rays += static_cast<double>(r.primary_rays + r.shadow_rays + r.leaf_only_rays);
    passes += static_cast<double>(r.trv_passes + r.list_passes + r.ist_passes);
  }
  state.counters["cycles_per_s"] = benchmark::Counter(cycles, benchmark::Counter::kIsRate);
  state.counters["rays_per_s"] = benchmark::Counter(rays, benchmark::Counter::kIsRate);
  state.counters["passes_per_s"] = benchmark::Counter(passes, benchmark::Counter::kIsRate);
}

void BM_SimFrameKitchenDefault(benchmark::State& state) { frame(state, 64, LvbMode::kOff); }
void BM_SimFrameKitchenTable6(benchmark::State& state) { frame(state, 7, LvbMode::kOff); }
void BM_SimFrameKitchenTable6Lvb(benchmark::State& state) { frame(state, 7, LvbMode::kPaper); }
BENCHMARK(BM_SimFrameKitchenDefault)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimFrameKitchenTable6)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimFrameKitchenTable6Lvb)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
