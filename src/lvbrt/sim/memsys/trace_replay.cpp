#include "lvbrt/sim/memsys/trace_replay.h"

#include <algorithm>
#include <bit>
#include <ostream>
#include <stdexcept>
#include <string>

#include "lvbrt/base/stopwatch.h"
#include "lvbrt/sim/core/engine.h"

namespace lvbrt::sim {
namespace {
constexpr std::uint32_t kPrefetchAhead = 16;  // entries (four host cache lines)
}  // namespace

TraceReplay::TraceReplay(MemorySystem& system, std::span<const TraceEntry> trace, ReplayOptions options)
    : Component("trace", system.core_clock()),
      system_(system),
      trace_(trace),
      options_(options),
      l1_(system.units()),
      responses_(system.units()),
      retries_(system.units()),
      hit_latency_(system.units()),
      cursor_(system.units(), 0),
      end_(system.units(), 0),
      outstanding_(system.units(), 0),
      blocked_(system.units(), 0),
      busy_until_(system.units(), 0),
      issued_(system.stats().counter("requests.issued", "trace entries accepted by an L1")),
      answered_count_(system.stats().counter("requests.answered", "trace entries answered")),
      hits_(system.stats().counter("requests.hits", "entries that hit in L1 at their first lookup")),
      misses_(system.stats().counter("requests.misses", "entries that started an L1 miss")),
      merged_(system.stats().counter("requests.merged_misses", "entries that joined a RAB row")),
      stalls_(system.stats().counter("requests.stalls", "refused lookups (retried later)")),
      latency_(system.stats().histogram("requests.latency", "core cycles from issue to answer")) {
  const std::size_t units = system.units();
  for (std::size_t u = 0; u < units; ++u) {
    // This front end ticks the L1s, so every answer and retry notice an L1 queues is queued
    // during the owner's visit of that requester, which reschedules it from the queues'
    // heads afterwards: those queues need no consumer. Only fills come from outside (the L2).
    l1_[u] = &system.l1(u);
    l1_[u]->set_owner(*this, static_cast<std::uint32_t>(u));
    responses_[u] = &l1_[u]->responses();
    retries_[u] = &l1_[u]->retries();
    hit_latency_[u] = l1_[u]->config().geometry.hit_latency;
  }
  if (trace.size() > kMaxTraceEntries) throw std::invalid_argument("trace: more than 2^32 - 1 entries (32-bit tokens)");
  // Group the entries by requester (a counting sort that keeps file order in each group).
  std::vector<std::uint32_t> count(units, 0);
  for (const TraceEntry& e : trace) {
    if (e.requester >= units) throw std::out_of_range("trace requester " + std::to_string(e.requester) + " out of range");
    ++count[e.requester];
  }
  std::uint32_t offset = 0;
  for (std::size_t u = 0; u < units; ++u) cursor_[u] = end_[u] = offset, offset += count[u];
  // Every element is written below: no zero-fill pass over what can be tens of megabytes.
  pending_ = std::make_unique_for_overwrite<Pending[]>(trace.size());
  if (options_.record_entries) {
    trace_index_.resize(trace.size());
    answers_.assign(trace.size(), 0);
    answer_cycle_.assign(trace.size(), kNever);
    outcomes_.assign(trace.size(), AccessResult::kStall);
  }
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const std::uint32_t pos = end_[trace[i].requester]++;
    pending_[pos] = {trace[i].cycle, trace[i].addr};
    if (options_.record_entries) trace_index_[pos] = static_cast<std::uint32_t>(i);
  }
  // Before the first tick a requester may issue at its first entry's own cycle.
  due_.reset(units, 0);
  for (std::size_t u = 0; u < units; ++u)
    if (cursor_[u] != end_[u]) due_.set(u, pending_[cursor_[u]].cycle);
  next_ = next_due_ = due_.advance();
  due_current_ = true;
  system.engine().add(*this);
}

// Latency and, with record_entries, the entry's records; the counts are count_answers'.
void TraceReplay::record_answer(std::uint32_t position, Cycle issued, Cycle now) {
  latency_.add(now - issued);
  if (options_.record_entries) record_entry(position, now);
}

void TraceReplay::record_entry(std::uint32_t position, Cycle now) {
  const std::uint32_t i = trace_index_[position];
  ++answers_[i];
  answer_cycle_[i] = now;
}

void TraceReplay::count_answers(std::uint32_t n) {
  answered_ += n;
  answered_count_ += n;
  // Progress is the engine's present time, the same for every answer taken in one visit.
  note_progress();
}

// Requester `requester`'s L1 got a fill ready at `fill`: its tick then produces the first
// answers for the cycle after, when the requester must be visited (L1Cache::set_owner).
// A requester already due by then needs nothing: next_ and this component's time in the
// engine are never later than the earliest key (each tick leaves next_ at it, and a lowered
// key lowers both), so its visit comes in time.
void TraceReplay::on_input(std::uint32_t requester, Cycle fill) {
  const Cycle ready = fill + 1;
  if (ready >= due_.key(requester)) return;
  wake(ready);
  due_.set(requester, ready);
  // A key after the earliest one leaves the earliest key's slots (due()) as they are.
  if (ready <= next_due_) due_current_ = false;
  next_ = std::min(next_, ready);
}

Cycle TraceReplay::issue_cycle(std::size_t r, Cycle now) const {
  if (blocked_[r] || cursor_[r] == end_[r]) return kNever;
  if (options_.max_outstanding && outstanding_[r] >= options_.max_outstanding) return kNever;
  return std::max(pending_[cursor_[r]].cycle, now + 1);
}

// visit() and visit_and_reschedule() are inlined into their callers: a visit is the front
// end's unit of work (about one per filled line), and the calls' saves and reloads of the
// requester's state were a measurable part of it.
[[gnu::always_inline]] inline void TraceReplay::visit(std::size_t r, Cycle now) {
  L1Cache& l1 = *l1_[r];
  // The requester's L1 first: its ticks in a cycle come before its owner's work. Under
  // --no-skip it is ticked every cycle, as the engine ticks every component.
  if (skip_idle())
    l1.catch_up(now);
  else
    l1.tick(now);
  // Retry notices cost no cycle; a replayed answer takes this cycle's slot.
  TimedQueue<std::uint8_t>& retry = *retries_[r];
  while (retry.ready(now)) retry.pop(), blocked_[r] = 0;
  if (now < busy_until_[r]) return;  // still in a run of answers or lookups taken earlier
  TimedQueue<ParkedRun>& q = *responses_[r];
  // The cycle of the requester's next lookup: now, or the end of the answers taken below.
  Cycle from = now;
  if (q.ready(now)) from = take_answers(r, now);
  // The lookups after a run of answers are issue_run's too when they come before the L1's
  // next tick: every tick before the run's end has run (quiet > from means the next one is
  // later), no answer is ready at the run's end (it stopped there) and none can be pushed for
  // it without a tick; the retry notices ready by then were all queued by ticks that have
  // run, and the per-cycle requester would have taken them, at no cost, in the run's cycles.
  // (A lookup in cycle now always may: the L1's ticks for now have run.)
  // With idle skipping the L1's fill promise may reach further than the L2's lead (no fill
  // can come to an L1 with no request outstanding); --no-skip keeps the lead, the reference.
  const Cycle quiet = skip_idle() ? l1.quiet_until_promised(now) : l1.quiet_until(now);
  if (from != now) {
    if (from >= quiet) return;
    while (retry.ready(from)) retry.pop(), blocked_[r] = 0;
  }
  if (!blocked_[r]) issue_run(r, from, quiet);
}

// A ready run of answers for requester r in cycle now, and the answers that follow it
// without a gap; returns the cycle after the last one.
[[gnu::always_inline]] inline Cycle TraceReplay::take_answers(std::size_t r, Cycle now) {
  L1Cache& l1 = *l1_[r];
  TimedQueue<ParkedRun>& q = *responses_[r];
  // Answers have priority over new input and are taken one per cycle, so the queued tokens
  // that are ready by their turn (a replayed row: one cycle apart) are answered in the
  // following cycles whatever else happens; take that whole run now, each at its own cycle.
  // A token queued later lands behind the run, so nothing can overtake it.
  // A run's requesters were parked in consecutive cycles and are answered in consecutive
  // cycles, so they share one latency; so do a row's runs, usually: the histogram takes each
  // stretch of equal latencies as one add (it is a sum).
  Cycle latency = 0;
  std::uint64_t same = 0;
  const auto answer = [&](const ParkedRun& run, Cycle c) {
    const Cycle l = c - run.parked;
    if (l != latency) {
      if (same) latency_.add(latency, same);
      latency = l, same = 0;
    }
    same += run.count;
    if (options_.record_entries)
      for (std::uint32_t i = 0; i < run.count; ++i) record_entry(run.token + i, c + i);
    return Cycle{run.count};
  };
  Cycle at = q.take_run(now, answer);
  // The L1's ticks in the run's cycles may queue the next answers (a filled row waiting for
  // this one starts at its end): those ticks are run now, ahead (L1Cache::catch_up has the
  // argument: the requester only answers until `at`, and no fill but those queued can be
  // ready before ahead_limit), and the run goes on with what they queued while it is ready
  // by its turn. Not under --no-skip, whose per-cycle ticks are the reference.
  // A run of one answer ends before any tick not yet run (the visit caught up to now).
  if (skip_idle() && at > now + 1) {
    const Cycle last_ahead = l1.ahead_limit(now);
    for (;;) {
      l1.catch_up(std::min(at - 1, last_ahead));
      const Cycle end = q.take_run(at, answer);
      if (end == at) break;
      at = end;
    }
  }
  latency_.add(latency, same);
  const auto answers = static_cast<std::uint32_t>(at - now);
  outstanding_[r] -= answers;
  in_flight_ -= answers;
  count_answers(answers);
  busy_until_[r] = at;
  last_taken_ = std::max(last_taken_, at - 1);
  return at;
}

// The requester's next lookups, from cycle `from` on (the visit's cycle now or the end of the
// answers it took), one per cycle while each would be made in its own cycle anyway, taken in
// this one visit. Why this gives the per-cycle results:
//  * a lookup at cycle c depends on the L1's tags and RAB rows, which change only by this
//    requester's own lookups (each L1 has one owner) and by the L1's ticks; the first L1
//    tick after now is not before `quiet` = quiet_until(now) (fills are pushed by the L2
//    with a known lead, replay ends are known; with idle skipping quiet_until_promised(now),
//    lowered to c + miss_fill_lead() by each Miss in cycle c of the run: an L1 with no
//    request outstanding gets no fill), so every lookup before it sees exactly what
//    it would see in its own cycle, and what it sends (a miss's request, ready at c + hop) is
//    the same;
//  * the requester does nothing else in those cycles: it is not blocked (a retry notice
//    needs an L1 tick), no answer is ready (the run stops at the response queue's head,
//    which only an L1 tick or this requester's own lookup can lower) and the entries are
//    due (the run stops at an entry with a later cycle, at a Stall, at the
//    max_outstanding limit or at the end of the trace);
//  * nothing else reads what the run changes before the cycle it belongs to: counters and
//    the latency histogram are sums, tokens are opaque names, and the L2 sees a request only
//    from its ready cycle.
[[gnu::always_inline]] inline void TraceReplay::issue_run(std::size_t r, Cycle from, Cycle quiet) {
  L1Cache& l1 = *l1_[r];
  const TimedQueue<ParkedRun>& q = *responses_[r];
  const std::uint32_t first = cursor_[r], end = end_[r];
  // Lookups that may still park a token (max_outstanding); outstanding_ never exceeds the limit.
  std::uint32_t room = options_.max_outstanding ? options_.max_outstanding - outstanding_[r] : ~std::uint32_t{0};
  // The run's counts, added once after it (sums: nothing reads them during the run).
  std::uint32_t hits = 0, misses = 0, parked = 0;
  bool stalled = false;
  const Cycle miss_lead = l1.miss_fill_lead();
  Cycle at = from;
  std::uint32_t pos = first;
  // 48 requesters read 48 interleaved runs; the hardware prefetcher does not keep up with
  // that many streams, and the next entry's load was the front end's main stall. Entries are
  // prefetched kPrefetchAhead ahead, once per looked-up entry, or once per host cache line
  // for a row's joins.
  constexpr auto kEntriesPerLine = static_cast<std::uint32_t>(64 / sizeof(Pending));
  const auto prefetch = [&](std::uint32_t p) {
    if (p + kPrefetchAhead < end) __builtin_prefetch(&pending_[p + kPrefetchAhead]);
  };
  // A local, so the joins' loop keeps it in a register (the stores through the L1's counters
  // could otherwise alias the option).
  const bool record = options_.record_entries;
  const auto looked_up = [&](std::uint32_t p, AccessResult res) {
    prefetch(p);
    if (record) outcomes_[trace_index_[p]] = res;
  };
  while (pos != end && room != 0) {
    const Pending& e = pending_[pos];
    if (e.cycle > at) break;
    // The entry's position is its token: unique while it is in flight.
    const AccessResult res = l1.access(e.addr, pos, at);
    if (res == AccessResult::kStall) {
      stalled = true;
      ++at;
      break;
    }
    looked_up(pos, res);
    if (res == AccessResult::kHit) {
      ++hits;
      record_answer(pos, at, at + hit_latency_[r]);
    } else {
      if (res == AccessResult::kMiss) {
        ++misses;
        // The request just sent may be answered from at + miss_fill_lead() on (a quiet
        // from fill_promise() assumed no request; a quiet from the lead is never later).
        quiet = std::min(quiet, at + miss_lead);
      }
      ++parked;
      --room;
    }
    ++pos;
    ++at;
    const Cycle stop = std::min(quiet, q.next_ready());
    if (at >= stop) break;
    if (res == AccessResult::kMiss && pos != end && l1.line_of(pending_[pos].addr) == l1.line_of(e.addr)) {
      // The entries after a miss usually look up the same line: each joins the new row while
      // it has room (L1Cache::join_missed_row), which pushes nothing and changes neither the
      // L1's next tick nor the response queue's head, so `stop` holds for them all and the
      // due ones before it are joined in one call.
      const std::uint64_t line = l1.line_of(e.addr);
      const std::uint32_t most = static_cast<std::uint32_t>(
          std::min<std::uint64_t>({room, l1.missed_row_room(), end - pos, stop - at}));  // stop > at here
      std::uint32_t n = 0;
      for (; n < most; ++n) {
        const Pending& next = pending_[pos + n];
        if (next.cycle > at + n || l1.line_of(next.addr) != line) break;
      }
      for (std::uint32_t k = 0; k < n; k += kEntriesPerLine) prefetch(pos + k);
      if (record)
        for (std::uint32_t k = 0; k < n; ++k) outcomes_[trace_index_[pos + k]] = AccessResult::kMergedMiss;
      if (n != 0) {
        l1.join_missed_row(pos, at, n);
        pos += n, at += n, parked += n, room -= n;
        if (at >= stop) break;
      }
    }
  }
  if (at == from) return;  // nothing issued
  cursor_[r] = pos;
  issued_ += pos - first;
  hits_ += hits;
  misses_ += misses;
  merged_ += parked - misses;
  outstanding_[r] += parked;
  in_flight_ += parked;
  if (hits) count_answers(hits);
  if (stalled) ++stalls_, blocked_[r] = 1;
  busy_until_[r] = at;
  last_taken_ = std::max(last_taken_, at - 1);
}

[[gnu::always_inline]] inline void TraceReplay::visit_and_reschedule(std::size_t r, Cycle now) {
  visit(r, now);
  due_.set_due(r, std::max(busy_until_[r], std::min({responses_[r]->next_ready(), retries_[r]->next_ready(),
                                                     issue_cycle(r, now), l1_[r]->owner_visit()})));
}

// Every requester whose key is at or before now (all of them under --no-skip), in index
// order; not inlined, so the tick's usual path has the one inlined visit.
[[gnu::noinline]] void TraceReplay::visit_each_due_by(Cycle now) {
  for (std::size_t r = 0; r < due_.slots(); ++r)
    if (!skip_idle() || due_.key(r) <= now) visit_and_reschedule(r, now);
}

void TraceReplay::tick(Cycle now) {
  if (!skip_idle()) {
    // Under --no-skip every requester is visited, which checks the due bookkeeping.
    visit_each_due_by(now);
  } else {
    // The requesters due now: those whose key is the earliest, when that is now. Keys are
    // never below now here (a visit leaves a later key; on_input is given later cycles), so
    // the scan is only a guard for a caller that skipped a due cycle.
    const Cycle earliest = due_current_ ? next_due_ : due_.advance();
    if (earliest == now) {
      const std::span<const std::uint64_t> due = due_.due();
      for (std::size_t w = 0; w < due.size(); ++w)
        for (std::uint64_t bits = due[w]; bits != 0; bits &= bits - 1)
          visit_and_reschedule(w * 64 + static_cast<std::size_t>(std::countr_zero(bits)), now);
    } else if (earliest < now) {
      visit_each_due_by(now);
    }
  }
  Cycle next = next_due_ = due_.advance();
  due_current_ = true;
  if (answered_ == trace_.size()) {
    // done() waits for the cycle of the last answer taken ahead; the engine must step there.
    if (last_taken_ > now)
      next = std::min(next, last_taken_);
    else  // the run ends in this cycle: every L1 as the engine would have left it
      for (L1Cache* l1 : l1_) l1->catch_up(now);
  }
  next_ = next;
}

bool TraceReplay::done() const {
  return answered_ == trace_.size() && system_.engine().now() >= clock().ps(last_taken_);
}

bool TraceReplay::busy() const { return in_flight_ != 0; }

void TraceReplay::dump(std::ostream& os) const {
  std::size_t blocked = 0;
  for (const std::uint8_t b : blocked_) blocked += b;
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
