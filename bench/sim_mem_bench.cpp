// Simulated memory requests per host second (issue 6 target: >= 20 M/s on one core) for the
// synthetic stream and random traces through the default memory system (Table 2 caches,
// 8 x GDDR3). Run: build/bench/lvbrt_bench_sim_mem --benchmark_counters_tabular=true
//
// Two timings per trace (docs/sim.md "Performance"):
//  * BM_SimMem<Kind>: the whole run_replay() call, as `lvbrt sim-mem` does it: building the
//    memory system, grouping the trace by requester, the simulation, finalize and the JSON.
//  * BM_SimMem<Kind>Simulate: only the engine run; the system and the per-trace state are
//    built with the timer paused.
// The trace itself is generated once, outside both. BM_SimMemLocalSimulate adds an L1-hit
// workload for comparison (see make()).

#include <benchmark/benchmark.h>

#include "lvbrt/sim/memsys/trace_replay.h"

namespace {

using namespace lvbrt::sim;

// "local" is stream within a 4 KB slice per requester (smaller than every L1): after a first
// pass every access hits, the locality a traversal unit re-reading a kd-tree's top levels
// sees. It is not part of the issue-6 target; it shows the rate when the L1s do their job.
std::vector<TraceEntry> make(const char* kind, std::uint64_t count) {
  SyntheticOptions o;
  o.kind = kind;
  o.count = count;
  if (o.kind == "local") {
    o.kind = "stream";
    o.footprint = std::uint64_t{o.requesters} * 4096;
  }
  return make_synthetic(o);
}

void set_rate(benchmark::State& state, std::size_t requests) {
  state.counters["req_per_s"] =
      benchmark::Counter(static_cast<double>(requests) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void replay(benchmark::State& state, const char* kind) {
  const auto trace = make(kind, static_cast<std::uint64_t>(state.range(0)));
  const MemoryConfig cfg;
  double cycles = 0, l1_hit = 0, gbps = 0;
  for (auto _ : state) {
    const ReplayRun run = run_replay(cfg, trace);
    cycles = static_cast<double>(run.result.core_cycles);
    l1_hit = run.stats["l1"]["trv"]["hit_rate"].get<double>();
    gbps = run.stats["dram"]["total"]["bandwidth_gbps"].get<double>();
    benchmark::DoNotOptimize(run.result.end_ps);
  }
  set_rate(state, trace.size());
  state.counters["sim_cycles"] = cycles;
  state.counters["l1_trv_hit"] = l1_hit;
  state.counters["dram_GBps"] = gbps;
}

void simulate_only(benchmark::State& state, const char* kind) {
  const auto trace = make(kind, static_cast<std::uint64_t>(state.range(0)));
  const MemoryConfig cfg;
  for (auto _ : state) {
    state.PauseTiming();
    auto system = std::make_unique<MemorySystem>(cfg);
    auto replayer = std::make_unique<TraceReplay>(*system, trace);
    state.ResumeTiming();
    system->engine().run([&] { return replayer->done(); });
    benchmark::DoNotOptimize(system->engine().now());
    state.PauseTiming();
    replayer.reset();
    system.reset();
    state.ResumeTiming();
  }
  set_rate(state, trace.size());
}

void BM_SimMemStream(benchmark::State& s) { replay(s, "stream"); }
void BM_SimMemRandom(benchmark::State& s) { replay(s, "random"); }
void BM_SimMemStreamSimulate(benchmark::State& s) { simulate_only(s, "stream"); }
void BM_SimMemRandomSimulate(benchmark::State& s) { simulate_only(s, "random"); }
void BM_SimMemLocalSimulate(benchmark::State& s) { simulate_only(s, "local"); }

BENCHMARK(BM_SimMemStream)->Arg(1 << 20)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SimMemRandom)->Arg(1 << 18)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SimMemStreamSimulate)->Arg(1 << 20)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SimMemRandomSimulate)->Arg(1 << 18)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SimMemLocalSimulate)->Arg(1 << 22)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
