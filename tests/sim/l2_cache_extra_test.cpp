// The L2's shortcuts. Its wakes (a blocked L2 is not woken by L1 requests; a request or a
// completion wakes it only as a new queue head) must give the per-cycle result: runs that
// keep the L2 blocked most of the time (few MSHRs, one L1 per entry, a small footprint for
// hits and merges) are compared in full with `--no-skip`. (Its install of a returning line,
// TagArray::install_absent, is checked against an independent LRU model in cache_lru_test.)

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "lvbrt/sim/memsys/trace_replay.h"

namespace lvbrt::sim {
namespace {

std::vector<TraceEntry> synthetic(const char* kind, std::uint64_t footprint) {
  SyntheticOptions o;
  o.kind = kind;
  o.count = 20000;
  o.requesters = 48;
  o.footprint = footprint;
  return make_synthetic(o);
}

TEST(L2Blocking, FewMshrsGiveTheSameResultsWithNoSkip) {
  struct Case {
    const char* kind;
    std::uint64_t footprint;
    std::uint32_t mshrs, merge;
  };
  for (const Case& k : {Case{"random", 1u << 28, 2, 16}, Case{"random", 1u << 16, 4, 1}, Case{"stream", 1u << 28, 1, 1},
                        Case{"strided", 1u << 20, 3, 2}}) {
    SCOPED_TRACE(std::string(k.kind) + " mshrs " + std::to_string(k.mshrs) + " merge " + std::to_string(k.merge));
    MemoryConfig cfg;
    for (UnitTypeMemory& u : cfg.units) u.l2.mshrs = k.mshrs, u.l2.mshr_merge = k.merge;
    const auto trace = synthetic(k.kind, k.footprint);
    const ReplayRun skip = run_replay(cfg, trace);
    cfg.skip_idle = false;
    const ReplayRun every_cycle = run_replay(cfg, trace);
    EXPECT_EQ(skip.stats, every_cycle.stats);
    EXPECT_EQ(skip.result.end_ps, every_cycle.result.end_ps);
    EXPECT_GT(skip.stats["l2"]["trv"]["stalls"].get<std::uint64_t>(), 0u) << "the L2 must block in this run";
  }
}

}  // namespace
}  // namespace lvbrt::sim
