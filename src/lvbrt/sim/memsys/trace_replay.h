#pragma once
// The trace front end: stands in for the units, one requester per L1. Each cycle a
// requester either takes one replayed answer from its L1 (answers have priority over new
// input, tni-simulator.md §3) or issues its next entry; after a Stall it waits for the L1's
// retry notice instead of polling, so stalled stretches cost no host time. Work whose cycles
// nothing can come between is taken in one visit: a run of replayed answers, and a run of
// lookups until the L1's next tick or answer (TraceReplay::issue_run has the argument), also
// right after a run of answers when the L1's next tick comes later.

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <span>
#include <vector>

#include "lvbrt/sim/cache/l1_cache.h"
#include "lvbrt/sim/core/component.h"
#include "lvbrt/sim/core/due_calendar.h"
#include "lvbrt/sim/core/stats.h"
#include "lvbrt/sim/memsys/memory_system.h"
#include "lvbrt/sim/memsys/trace.h"

namespace lvbrt::sim {

struct ReplayOptions {
  std::uint32_t max_outstanding = 0;  ///< per requester; 0 = unlimited (bounded by the RAB), 1 = blocking
  bool record_entries = false;        ///< keep per-entry first lookup result, answer count and cycle (tests)
};

/// Registers requests.{issued, answered, hits, misses, merged_misses, stalls} and the
/// histogram requests.latency (core cycles from issue to answer).
///
/// Layout, for speed (docs/sim.md "Performance"): the trace is copied once into per-requester
/// runs in issue order, so each requester reads its entries sequentially; the per-requester
/// state lives in parallel arrays; each requester keeps the earliest cycle it can have work
/// (its key in `due_`), lowered when the L2 sends its L1 a fill (on_input), so a tick visits
/// only the requesters that are due (under `--no-skip`, all of them) and finds them, and the
/// next due cycle, without a pass over all requesters. An in-flight request's token is its
/// entry's position in the grouped trace; its L1 hands it back with the cycle it was parked,
/// its issue cycle, for the latency histogram.
class TraceReplay final : public Component {
 public:
  /// Adds itself to the system's engine (after the caches). The trace must outlive it.
  TraceReplay(MemorySystem& system, std::span<const TraceEntry> trace, ReplayOptions options = {});

  void tick(Cycle now) override;
  Cycle next_active() const override { return next_; }
  bool busy() const override;
  void dump(std::ostream& os) const override;
  void on_input(std::uint32_t requester, Cycle fill) override;  // an L1 fill (L1Cache::set_owner)

  /// Every entry answered, and simulated time has reached the last cycle of work taken ahead
  /// (a run of replayed answers or of lookups is taken when its first one is due).
  bool done() const;
  std::uint64_t answered() const { return answered_; }
  /// How many times each entry was answered (conservation: all ones at the end; record_entries only).
  const std::vector<std::uint8_t>& answer_counts() const { return answers_; }
  /// Core cycle at which each entry was answered (record_entries only).
  const std::vector<Cycle>& answer_cycles() const { return answer_cycle_; }
  /// First lookup result per entry (record_entries only).
  const std::vector<AccessResult>& outcomes() const { return outcomes_; }

 private:
  struct Pending {  // one trace entry, in its requester's issue order
    Cycle cycle;  // not before this cycle
    std::uint64_t addr;
  };
  void visit(std::size_t r, Cycle now);        // one requester's work in cycle now
  void visit_and_reschedule(std::size_t r, Cycle now);  // visit, then r's next due cycle
  void visit_each_due_by(Cycle now);  // the slow path of tick()
  Cycle take_answers(std::size_t r, Cycle now);  // a ready run of answers and those after it; the cycle after them
  void issue_run(std::size_t r, Cycle from, Cycle quiet);  // its lookups from cycle from on that nothing can come between (r not blocked)
  Cycle issue_cycle(std::size_t r, Cycle now) const;  // when r may issue next, kNever if it may not
  void record_answer(std::uint32_t position, Cycle issued, Cycle now);  // one answer's latency and records
  void record_entry(std::uint32_t position, Cycle now);  // an answer's per-entry records (record_entries only)
  void count_answers(std::uint32_t n);  // the counts of the answers one visit took

  MemorySystem& system_;
  std::span<const TraceEntry> trace_;
  ReplayOptions options_;
  // Per requester (unit index).
  std::vector<L1Cache*> l1_;
  std::vector<TimedQueue<ParkedRun>*> responses_;
  std::vector<TimedQueue<std::uint8_t>*> retries_;
  std::vector<Cycle> hit_latency_;
  std::vector<std::uint32_t> cursor_, end_;  // positions in pending_
  std::vector<std::uint32_t> outstanding_;
  std::vector<std::uint8_t> blocked_;        // stalled: waits for the L1's retry notice
  DueCalendar due_;                          // per requester: earliest cycle with possible work
  Cycle next_due_ = kNever;                  // the earliest key at the last due_.advance()
  bool due_current_ = false;                 // no key changed since then: due_.due() still holds
  std::vector<Cycle> busy_until_;            // busy with answers or lookups taken ahead until this cycle
  // All entries grouped by requester, each group in file order.
  std::unique_ptr<Pending[]> pending_;
  std::vector<std::uint32_t> trace_index_;   // position -> trace index (record_entries only)
  // Per trace entry (record_entries only).
  std::vector<std::uint8_t> answers_;
  std::vector<Cycle> answer_cycle_;
  std::vector<AccessResult> outcomes_;
  std::uint64_t answered_ = 0, in_flight_ = 0;
  Cycle last_taken_ = 0;  // latest cycle of an answer or lookup taken ahead of its cycle
  Cycle next_ = kNever;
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
