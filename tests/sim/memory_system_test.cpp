// The assembled memory system: end-to-end latency from the formulas, conservation,
// determinism and skip equivalence (tni-simulator.md §5.1, §5.6, §5.8).

#include <malloc.h>

#include <gtest/gtest.h>

#include "lvbrt/sim/memsys/trace_replay.h"

namespace lvbrt::sim {
namespace {

std::uint64_t total(const StatsRegistry& s, const MemoryConfig& c, const std::string& key) {
  std::uint64_t n = 0;
  for (std::uint32_t ch = 0; ch < c.dram.channels; ++ch) n += s.value("dram.ch" + std::to_string(ch) + "." + key);
  return n;
}

// The estimate a driver checks before building (MemoryConfig::host_bytes) against what the
// build really allocates, as glibc counts it (heap and mmapped chunks), for configurations
// dominated by different structures: the defaults, big L1 tag arrays, big RABs, big L2
// MSHR files. A size term left out or counted twice moves one of them past a factor of two.
TEST(MemorySystem, HostBytesEstimatesWhatTheBuildAllocatesWithinAFactorOfTwo) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer replaces malloc, so mallinfo2 does not count the build";
#else
  std::vector<std::pair<const char*, MemoryConfig>> configs(4);
  configs[0].first = "defaults";
  configs[1].first = "1 MB L1s";
  for (UnitTypeMemory& u : configs[1].second.units) u.l1.geometry.size_bytes = 1 << 20;
  configs[2].first = "256 x 256 RAB";
  for (UnitTypeMemory& u : configs[2].second.units) u.l1.rab_rows = 256, u.l1.rays_per_row = 256;
  configs[3].first = "4096 x 1024 L2 MSHRs";
  for (UnitTypeMemory& u : configs[3].second.units) u.l2.mshrs = 4096, u.l2.mshr_merge = 1024;
  for (const auto& [name, cfg] : configs) {
    SCOPED_TRACE(name);
    const auto in_use = [] {
      const struct mallinfo2 m = ::mallinfo2();
      return static_cast<double>(m.uordblks + m.hblkhd);
    };
    const double before = in_use();
    auto system = std::make_unique<MemorySystem>(cfg);
    const double built = in_use() - before;
    const double estimate = static_cast<double>(cfg.host_bytes());
    EXPECT_GT(estimate, built / 2) << "allocated " << built << " bytes";
    EXPECT_LT(estimate, built * 2) << "allocated " << built << " bytes";
  }
#endif
}

// Accepted configurations whose single requests take longer than the default watchdog
// (1,000,000 core cycles) without any progress note: a huge extra latency, slow banks, a
// DRAM clock 10^5 times slower than the core. Each aborted with a watchdog error before the
// watchdog was raised to 4 x MemoryConfig::quiet_stretch_ps().
TEST(MemorySystem, SlowButValidConfigurationsFinishUnderTheWatchdog) {
  std::vector<std::pair<const char*, MemoryConfig>> configs(3);
  configs[0].first = "extra_latency 2^30";
  configs[0].second.dram.extra_latency = 1u << 30;
  configs[1].first = "tRAS = tRC = 2^20";
  configs[1].second.dram.timing.tRAS = configs[1].second.dram.timing.tRC = 1u << 20;
  configs[2].first = "core 100 GHz, DRAM 1 MHz";
  configs[2].second.core_mhz = 100000, configs[2].second.dram_mhz = 1;
  // Two rows of one bank back to back (a conflict: PRE after tRAS, ACT after tRC), a hit.
  const std::vector<TraceEntry> trace{{0, 0, 0}, {0, 1, 1u << 20}, {0, 2, 64}, {5, 0, 0}};
  for (const auto& [name, cfg] : configs) {
    SCOPED_TRACE(name);
    MemorySystem system(cfg);
    EXPECT_GE(system.engine().options().watchdog_ps, 4 * cfg.quiet_stretch_ps());
    EXPECT_GT(4 * cfg.quiet_stretch_ps(), cfg.watchdog_cycles * system.core_clock().period_ps());  // the case is real
    TraceReplay replay(system, trace, ReplayOptions{0, true});
    EXPECT_NO_THROW(system.engine().run([&] { return replay.done(); }));
    EXPECT_EQ(replay.answered(), trace.size());
    EXPECT_TRUE(system.quiescent());
  }
}

// One cold miss: L1 -> hop -> L2 lookup -> DRAM (closed bank) -> L2 -> hop -> L1 replay.
TEST(MemorySystem, ColdMissLatencyIsTheSumOfItsParts) {
  for (std::uint32_t dram_mhz : {1000u, 800u}) {
    SCOPED_TRACE(dram_mhz);
    MemoryConfig cfg;
    cfg.dram_mhz = dram_mhz;
    const std::vector<TraceEntry> trace{{0, 0, 0x40000}};
    MemorySystem system(cfg);
    TraceReplay replay(system, trace, ReplayOptions{0, true});
    system.engine().run([&] { return replay.done(); });
    const ClockDomain core = system.core_clock(), dram = system.dram_clock();
    const L2Config& l2 = cfg.units[0].l2;
    const Cycle at_l2 = 0 + cfg.hop_latency;
    const Cycle leaves_l2 = at_l2 + l2.geometry.hit_latency;
    const Cycle act = dram.cycle_after(core.ps(leaves_l2));
    // tni-simulator.md §1.4: 32 B per column command (BL 4 x 4 B x 2 chips), one every
    // tCCD = 2 cycles, each burst 2 cycles long on the DDR bus (BL / 2).
    const std::uint32_t atoms = l2.geometry.line_bytes / 32;
    const Cycle last_rd = act + cfg.dram.timing.tRCD + (atoms - 1) * 2;
    const Cycle data = last_rd + cfg.dram.timing.CL + 2;
    const Cycle back_at_l2 = core.cycle_after(dram.ps(data));
    const Cycle l1_fill = back_at_l2 + l2.geometry.hit_latency + cfg.hop_latency;
    EXPECT_EQ(replay.answer_cycles()[0], l1_fill + 1);
  }
}

std::vector<TraceEntry> synthetic(const char* kind, std::uint64_t count, std::uint32_t requesters = 48) {
  SyntheticOptions o;
  o.kind = kind;
  o.count = count;
  o.requesters = requesters;
  o.footprint = 1u << 24;
  o.stride = 2048 + 64;
  return make_synthetic(o);
}

TEST(MemorySystem, EveryRequestAnsweredOnceAndEverythingDrains) {
  for (const char* kind : {"stream", "random", "strided"}) {
    SCOPED_TRACE(kind);
    const MemoryConfig cfg;
    const auto trace = synthetic(kind, 30000);
    MemorySystem system(cfg);
    TraceReplay replay(system, trace, ReplayOptions{0, true});
    system.engine().run([&] { return replay.done(); });
    for (std::size_t i = 0; i < trace.size(); ++i) ASSERT_EQ(replay.answer_counts()[i], 1) << "entry " << i;
    EXPECT_TRUE(system.quiescent()) << system.engine().dump();
    for (std::size_t u = 0; u < system.units(); ++u) EXPECT_EQ(system.l1(u).rows_in_use(), 0u);
    for (std::size_t t = 0; t < 3; ++t) EXPECT_EQ(system.l2(t).mshrs_in_use(), 0u);
    // Bookkeeping identities between the levels.
    const StatsRegistry& s = system.stats();
    std::uint64_t l2_misses = 0;
    for (const auto& u : cfg.units) {
      const std::string l1 = "l1." + u.name + ".", l2 = "l2." + u.name + ".";
      EXPECT_EQ(s.value(l1 + "accesses"), s.value(l1 + "hits") + s.value(l1 + "misses") + s.value(l1 + "merged_misses"));
      EXPECT_EQ(s.value(l1 + "replays"), s.value(l1 + "misses") + s.value(l1 + "merged_misses"));
      EXPECT_EQ(s.value(l2 + "accesses"), s.value(l1 + "misses")) << "one L2 lookup per L1 row";
      EXPECT_EQ(s.value(l2 + "accesses"), s.value(l2 + "hits") + s.value(l2 + "misses") + s.value(l2 + "merged_misses"));
      EXPECT_EQ(s.value(l2 + "fills"), s.value(l2 + "misses"));
      l2_misses += s.value(l2 + "misses");
    }
    EXPECT_EQ(total(s, cfg, "reads"), l2_misses) << "one DRAM read per L2 miss";
    EXPECT_EQ(total(s, cfg, "row_hits") + total(s, cfg, "row_misses") + total(s, cfg, "row_conflicts"), l2_misses);
    EXPECT_EQ(total(s, cfg, "bytes"), l2_misses * cfg.units[0].l2.geometry.line_bytes);
    EXPECT_EQ(s.value("requests.answered"), trace.size());
  }
}

TEST(MemorySystem, DeterministicAcrossRunsAndWithNoSkip) {
  for (const char* kind : {"random", "strided"}) {
    SCOPED_TRACE(kind);
    const auto trace = synthetic(kind, 6000, 12);
    MemoryConfig cfg;
    const ReplayRun a = run_replay(cfg, trace), b = run_replay(cfg, trace);
    cfg.skip_idle = false;
    const ReplayRun c = run_replay(cfg, trace);
    EXPECT_EQ(a.stats, b.stats);
    EXPECT_EQ(a.result.end_ps, b.result.end_ps);
    EXPECT_EQ(a.stats, c.stats) << "--no-skip must not change anything";
    EXPECT_EQ(a.result.end_ps, c.result.end_ps);
    EXPECT_LT(a.result.engine_ticks, c.result.engine_ticks);
  }
}

// What only the skipping run does in the front end (L1s ticked late at each visit, and
// ahead of an answer run) against --no-skip, which ticks every L1 every cycle, on many small
// systems whose rows fill back to back: bursts of one line per requester, mostly new lines
// as in stream, else one of 12 lines sharing an L1 set (hits after evictions); RABs of 2 to
// 6 rows of 2 to 12 requesters, L2 latencies (the fill lead) of 1 to 12, entries mostly as
// fast as accepted with some gaps. Every statistic and the end time must be the same. (The
// lookup and answer runs are taken in both modes; tests/sim/identity checks those against a
// recording.) Ticks run ahead past the requester's next lookups make it fail.
TEST(MemorySystem, FrontEndShortcutsEqualNoSkipOnBurstyTraces) {
  std::uint64_t x = 0x2545f4914f6cdd1dull;
  const auto next = [&](std::uint64_t n) {
    x ^= x >> 12, x ^= x << 25, x ^= x >> 27;
    return (x * 0x2545f4914f6cdd1dull >> 11) % n;
  };
  for (int seed = 0; seed < 60; ++seed) {
    SCOPED_TRACE(seed);
    MemoryConfig cfg;
    for (UnitTypeMemory& u : cfg.units) {
      u.count = 2;
      u.l1.rab_rows = static_cast<std::uint32_t>(2 + next(5));
      u.l1.rays_per_row = static_cast<std::uint32_t>(2 + next(11));
      u.l2.geometry.hit_latency = static_cast<std::uint32_t>(1 + next(12));
      u.l2.mshrs = static_cast<std::uint32_t>(2 + next(15));
    }
    std::vector<TraceEntry> trace;
    const std::uint32_t requesters = cfg.total_units();
    std::vector<Cycle> at(requesters, 0);
    std::vector<std::uint64_t> fresh(requesters, 0);
    for (int burst = 0; burst < 600; ++burst) {
      const auto r = static_cast<std::uint32_t>(next(requesters));
      // Mostly the requester's next new line (as in stream), else one of 12 lines that share
      // an L1 set (hits and evictions).
      const std::uint64_t line =
          (std::uint64_t{r} << 24) + (next(4) != 0 ? (1 << 20) + fresh[r]++ : next(12) * 64);
      const std::uint64_t length = 1 + next(14);
      if (next(16) == 0) at[r] += next(200);
      for (std::uint64_t k = 0; k < length; ++k) trace.push_back({at[r], r, line * 64 + 8 * (k % 8)});
    }
    const ReplayRun skip = run_replay(cfg, trace);
    cfg.skip_idle = false;
    const ReplayRun reference = run_replay(cfg, trace);
    ASSERT_EQ(skip.stats, reference.stats);
    ASSERT_EQ(skip.result.end_ps, reference.result.end_ps);
  }
}

// The L1's fill promise (L1Cache::fill_promise, ahead_limit): with no request outstanding no
// fill can come, so lookup runs and ticks run ahead may go past the L2's lead; with one
// outstanding they may not. One requester: misses of A and B, a long row of A (its replay
// lasts longer than the lead; B's fill lands during it, while the requester is busy
// answering), then C, which stalls on the full RAB, then hits on A and new lines. A promise
// that ignored B (ticks run ahead past B's fill, or lookups past it) moves B's install and
// the stall cycles; every statistic must equal --no-skip's.
TEST(MemorySystem, FillPromiseEqualsNoSkipWithOneRequestOutstanding) {
  for (std::uint32_t latency = 1; latency <= 6; ++latency)
    for (std::uint32_t row = 8; row <= 40; row += 8) {
      SCOPED_TRACE(testing::Message() << "latency " << latency << ", row " << row);
      MemoryConfig cfg;
      for (UnitTypeMemory& u : cfg.units) {
        u.l1.rab_rows = 2;
        u.l1.rays_per_row = 40;
        u.l2.geometry.hit_latency = latency;
      }
      std::vector<TraceEntry> trace;
      Cycle at = 0;
      const auto access = [&](std::uint64_t line, std::uint32_t n) {
        for (std::uint32_t k = 0; k < n; ++k) trace.push_back({at++, 0, line * 64 + 8 * (k % 8)});
      };
      // Lines 256 apart are in one DRAM channel, in neighbouring banks: B's data comes tRRD
      // after A's, later than the lead and before A's replay ends.
      access(0x1000, 1);        // A
      access(0x1100, 1);        // B: the second row
      access(0x1000, row - 1);  // A's row grows to `row` requesters
      access(0x1200, 1);        // C: no free row, a stall
      access(0x1000, 30);   // hits on A while C's row waits
      access(0x4000, 3);
      access(0x1000, 30);
      const ReplayRun skip = run_replay(cfg, trace);
      cfg.skip_idle = false;
      const ReplayRun reference = run_replay(cfg, trace);
      ASSERT_EQ(skip.stats, reference.stats);
      ASSERT_EQ(skip.result.end_ps, reference.result.end_ps);
    }
}

TEST(MemorySystem, TraceGapsAreSkippedAndDoNotTripTheWatchdog) {
  MemoryConfig cfg;
  cfg.watchdog_cycles = 1000;
  const std::vector<TraceEntry> trace{{0, 0, 0x100}, {5'000'000, 0, 0x200}, {5'000'001, 30, 0x100}};
  MemorySystem system(cfg);
  TraceReplay replay(system, trace, ReplayOptions{0, true});
  system.engine().run([&] { return replay.done(); });
  EXPECT_GE(replay.answer_cycles()[1], 5'000'000u);
  EXPECT_LT(system.engine().steps(), 1000u);
}

}  // namespace
}  // namespace lvbrt::sim
