#pragma once
// The trace front end: stands in for the units, one requester per L1. Each cycle a
// requester either takes one replayed answer from its L1 (answers have priority over new
// input, tni-simulator.md §3) or issues its next entry; after a Stall it waits for the L1's
// retry notice instead of polling, so stalled stretches cost no host time.

#include <cstdint>
#include <iosfwd>
#include <span>
#include <vector>

#include "lvbrt/sim/cache/l1_cache.h"
#include "lvbrt/sim/core/component.h"
#include "lvbrt/sim/core/stats.h"
#include "lvbrt/sim/memsys/memory_system.h"
#include "lvbrt/sim/memsys/trace.h"

namespace lvbrt::sim {

struct ReplayOptions {
  std::uint32_t max_outstanding = 0;  ///< per requester; 0 = unlimited (bounded by the RAB), 1 = blocking
  bool record_outcomes = false;       ///< keep each entry's first lookup result (tests)
};

/// Registers requests.{issued, answered, hits, misses, merged_misses, stalls} and the
/// histogram requests.latency (core cycles from issue to answer).
class TraceReplay final : public Component {
 public:
  /// Adds itself to the system's engine (after the caches). The trace must outlive it.
  TraceReplay(MemorySystem& system, std::span<const TraceEntry> trace, ReplayOptions options = {});

  void tick(Cycle now) override;
  Cycle next_active() const override;
  bool busy() const override;
  void dump(std::ostream& os) const override;

  bool done() const { return answered_ == trace_.size(); }
  std::uint64_t answered() const { return answered_; }
  /// How many times each entry was answered (conservation: all ones at the end).
  const std::vector<std::uint8_t>& answer_counts() const { return answers_; }
  /// Core cycle at which each entry was answered.
  const std::vector<Cycle>& answer_cycles() const { return answer_cycle_; }
  /// First lookup result per entry (record_outcomes only).
  const std::vector<AccessResult>& outcomes() const { return outcomes_; }

 private:
  struct Requester {
    L1Cache* l1;
    std::vector<std::uint32_t> entries;  // indices into trace_
    std::size_t cursor = 0;
    std::uint32_t outstanding = 0;
    bool blocked = false;
  };
  void answer(std::uint32_t entry, Cycle now);

  MemorySystem& system_;
  std::span<const TraceEntry> trace_;
  ReplayOptions options_;
  std::vector<Requester> req_;
  std::vector<std::uint8_t> answers_;
  std::vector<Cycle> issue_cycle_, answer_cycle_;
  std::vector<AccessResult> outcomes_;
  std::uint64_t answered_ = 0, in_flight_ = 0;
  Cycle now_ = 0;
  bool ticked_ = false;
  std::uint64_t &issued_, &answered_count_, &hits_, &misses_, &merged_, &stalls_;
  Histogram& latency_;
};

/// Outcome of one replay.
struct ReplayResult {
  Ps end_ps = 0;
  Cycle core_cycles = 0;
  std::uint64_t requests = 0;
  double host_seconds = 0;
  std::uint64_t engine_steps = 0, engine_ticks = 0;
};

/// Runs a whole trace on a fresh system built from `config`, finalizes the statistics and
/// returns them with the timing. `progress` (may be null) is called about every 2^20 answers.
struct ReplayRun {
  ReplayResult result;
  nlohmann::json stats;
};
ReplayRun run_replay(const MemoryConfig& config, std::span<const TraceEntry> trace, ReplayOptions options = {},
                     void (*progress)(std::uint64_t answered, std::uint64_t total) = nullptr);

}  // namespace lvbrt::sim
