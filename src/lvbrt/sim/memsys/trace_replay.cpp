#include "lvbrt/sim/memsys/trace_replay.h"

#include <algorithm>
#include <ostream>

#include "lvbrt/base/stopwatch.h"
#include "lvbrt/sim/core/engine.h"

namespace lvbrt::sim {

TraceReplay::TraceReplay(MemorySystem& system, std::span<const TraceEntry> trace, ReplayOptions options)
    : Component("trace", system.core_clock()),
      system_(system),
      trace_(trace),
      options_(options),
      req_(system.units()),
      answers_(trace.size(), 0),
      issue_cycle_(trace.size(), 0),
      answer_cycle_(trace.size(), kNever),
      issued_(system.stats().counter("requests.issued", "trace entries accepted by an L1")),
      answered_count_(system.stats().counter("requests.answered", "trace entries answered")),
      hits_(system.stats().counter("requests.hits", "entries that hit in L1 at their first lookup")),
      misses_(system.stats().counter("requests.misses", "entries that started an L1 miss")),
      merged_(system.stats().counter("requests.merged_misses", "entries that joined a RAB row")),
      stalls_(system.stats().counter("requests.stalls", "refused lookups (retried later)")),
      latency_(system.stats().histogram("requests.latency", "core cycles from issue to answer")) {
  for (std::size_t u = 0; u < req_.size(); ++u) {
    req_[u].l1 = &system.l1(u);
    req_[u].l1->responses().set_consumer(this);
  }
  for (std::size_t i = 0; i < trace.size(); ++i) req_.at(trace[i].requester).entries.push_back(static_cast<std::uint32_t>(i));
  if (options_.record_outcomes) outcomes_.assign(trace.size(), AccessResult::kStall);
  system.engine().add(*this);
}

void TraceReplay::answer(std::uint32_t entry, Cycle now) {
  ++answers_[entry];
  answer_cycle_[entry] = now;
  latency_.add(now - issue_cycle_[entry]);
  ++answered_;
  ++answered_count_;
  note_progress();
}

void TraceReplay::tick(Cycle now) {
  now_ = now;
  ticked_ = true;
  for (Requester& r : req_) {
    TimedQueue<std::uint32_t>& q = r.l1->responses();
    // Retry notices cost no cycle; a replayed answer takes this cycle's slot.
    while (q.ready(now) && q.front() == kRetryToken) q.pop(), r.blocked = false;
    if (q.ready(now)) {
      answer(q.pop(), now);
      --r.outstanding;
      --in_flight_;
      continue;
    }
    if (r.blocked || r.cursor == r.entries.size()) continue;
    if (options_.max_outstanding && r.outstanding >= options_.max_outstanding) continue;
    const std::uint32_t e = r.entries[r.cursor];
    if (trace_[e].cycle > now) continue;
    const AccessResult res = r.l1->access(trace_[e].addr, e, now);
    if (res == AccessResult::kStall) {
      ++stalls_;
      r.blocked = true;
      continue;
    }
    ++r.cursor;
    ++issued_;
    issue_cycle_[e] = now;
    if (options_.record_outcomes) outcomes_[e] = res;
    if (res == AccessResult::kHit) {
      ++hits_;
      answer(e, now + r.l1->config().geometry.hit_latency);
    } else {
      ++(res == AccessResult::kMiss ? misses_ : merged_);
      ++r.outstanding;
      ++in_flight_;
    }
  }
}

Cycle TraceReplay::next_active() const {
  Cycle n = kNever;
  for (const Requester& r : req_) {
    n = std::min(n, r.l1->responses().next_ready());
    if (r.blocked || r.cursor == r.entries.size()) continue;
    if (options_.max_outstanding && r.outstanding >= options_.max_outstanding) continue;
    const Cycle at = trace_[r.entries[r.cursor]].cycle;
    n = std::min(n, ticked_ ? std::max(at, now_ + 1) : at);
  }
  return n;
}

bool TraceReplay::busy() const { return in_flight_ != 0; }

void TraceReplay::dump(std::ostream& os) const {
  std::size_t blocked = 0;
  for (const Requester& r : req_) blocked += r.blocked;
  os << "answered " << answered_ << "/" << trace_.size() << ", in flight " << in_flight_ << ", blocked requesters " << blocked;
}

ReplayRun run_replay(const MemoryConfig& config, std::span<const TraceEntry> trace, ReplayOptions options,
                     void (*progress)(std::uint64_t, std::uint64_t)) {
  MemorySystem system(config);
  TraceReplay replay(system, trace, options);
  Stopwatch watch;
  if (progress) {
    std::uint64_t next_report = 1u << 20;
    system.engine().run([&] {
      if (replay.answered() >= next_report) {
        progress(replay.answered(), trace.size());
        next_report += 1u << 20;
      }
      return replay.done();
    });
  } else {
    system.engine().run([&] { return replay.done(); });
  }
  ReplayRun out;
  out.result.host_seconds = watch.seconds();
  // The run ends with the last answer (the DRAM may still be idle-ticking nothing).
  out.result.end_ps = system.engine().now();
  out.result.core_cycles = system.core_clock().cycle_at_or_after(out.result.end_ps);
  out.result.requests = trace.size();
  out.result.engine_steps = system.engine().steps();
  out.result.engine_ticks = system.engine().ticks();
  system.finalize(out.result.end_ps);
  out.stats = system.stats().to_json();
  return out;
}

}  // namespace lvbrt::sim
