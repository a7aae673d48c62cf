#pragma once
// What the memory-system fuzz targets assert about a run they may make: a trace replayed
// through a system built from an accepted configuration answers every entry exactly once,
// leaves nothing outstanding, raises no SimulationError (deadlock, watchdog), and, when it is
// short enough to tick every cycle, gives the same statistics and answer cycles with
// `--no-skip` (tni-simulator.md §5.8). Any violation aborts, which libFuzzer reports.

#include <cstdio>
#include <cstdlib>
#include <span>

#include "lvbrt/sim/core/sim_error.h"
#include "lvbrt/sim/memsys/memory_system.h"
#include "lvbrt/sim/memsys/trace_replay.h"

namespace lvbrt::fuzz {

// Bounds on a run, so an input costs milliseconds: the per-cycle reference ticks every
// component in every cycle, so it runs only for short simulated stretches.
inline constexpr std::uint64_t kMaxHostBytes = 64u << 20;
inline constexpr sim::Cycle kMaxNoSkipCycles = 20000;

[[noreturn]] inline void fail(const char* what, const char* detail = "") {
  std::fprintf(stderr, "replay check failed: %s %s\n", what, detail);
  std::abort();
}

struct CheckedRun {
  nlohmann::json stats;
  std::vector<sim::Cycle> answer_cycles;
  sim::Cycle end_cycle = 0;
};

inline CheckedRun replay_checked(const sim::MemoryConfig& config, std::span<const sim::TraceEntry> trace) {
  CheckedRun out;
  try {
    sim::MemorySystem system(config);
    sim::TraceReplay replay(system, trace, sim::ReplayOptions{0, true});
    system.engine().run([&] { return replay.done(); });
    for (const std::uint8_t n : replay.answer_counts())
      if (n != 1) fail("an entry was answered other than once");
    if (!system.quiescent()) fail("requests still outstanding at the end");
    out.end_cycle = system.core_clock().cycle_at_or_after(system.engine().now());
    system.finalize(system.engine().now());
    out.stats = system.stats().to_json();
    out.answer_cycles = replay.answer_cycles();
  } catch (const sim::SimulationError& e) {
    fail("simulation error:", e.what());
  }
  return out;
}

/// Replays `trace` (requesters must be below config.total_units()) and checks it. The
/// configuration's watchdog stays as given: the memory system raises a short one above the
/// longest quiet stretch the configuration allows, so it may fire only on a hang.
inline void check_replay(sim::MemoryConfig config, std::span<const sim::TraceEntry> trace) {
  if (trace.empty() || config.host_bytes() > kMaxHostBytes) return;
  config.skip_idle = true;
  const CheckedRun skip = replay_checked(config, trace);
  if (skip.end_cycle > kMaxNoSkipCycles) return;
  config.skip_idle = false;
  const CheckedRun every_cycle = replay_checked(config, trace);
  if (skip.answer_cycles != every_cycle.answer_cycles) fail("answer cycles differ with --no-skip");
  if (skip.stats != every_cycle.stats) fail("statistics differ with --no-skip");
}

}  // namespace lvbrt::fuzz
