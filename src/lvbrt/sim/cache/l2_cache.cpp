#include "lvbrt/sim/cache/l2_cache.h"

#include <algorithm>
#include <cassert>
#include <ostream>

#include "lvbrt/sim/core/engine.h"

namespace lvbrt::sim {

L2Cache::L2Cache(std::string name, ClockDomain clock, const L2Config& config, CacheCounters counters,
                 MemoryPort& memory, Cycle hop_latency)
    : Component(std::move(name), clock),
      config_(config),
      c_(counters),
      memory_(memory),
      read_{0, 0, config.geometry.line_bytes, false, memory.add_client(*this)},
      response_delay_(config.geometry.hit_latency + hop_latency),
      tags_(config.geometry.sets(), config.geometry.ways),
      mshr_(config.mshrs, config.mshr_merge),
      to_memory_(config.mshrs, std::max<Cycle>(1, config.geometry.hit_latency)),
      returns_(config.mshrs, 1) {}

void L2Cache::attach(L1Cache& l1) {
  l1.requests().set_consumer(this, static_cast<std::uint32_t>(l1s_.size()));
  // Fills are pushed only in tick(), each ready response_delay_ cycles later.
  l1.set_fill_lead(response_delay_);
  l1s_.push_back(&l1);
  request_ready_.push_back(l1.requests().next_ready());
  request_line_.push_back(l1.requests().empty() ? 0 : l1.requests().front());
}

// Queue entries are in ready order, so a push changes the head only when the queue was
// empty (its head ready cycle kNever); the pushed entry is the head then (on_input comes
// after the entry is stored). Only a new head wakes the L2, and only when it is not blocked:
// behind a head the L2 is already due by that head's cycle (next_active() after every
// unblocked tick reads request_ready_); while blocked a tick makes no lookup, so a tick for
// a request alone would change nothing, and the tick that unblocks (a return) asks
// next_active() again.
void L2Cache::on_input(std::uint32_t l1, Cycle ready) {
  if (ready < request_ready_[l1]) {
    request_ready_[l1] = ready;
    request_line_[l1] = l1s_[l1]->requests().front();
    if (!blocked_) wake(ready);
  }
}

// Called when the memory knows t, possibly well before it (MemoryPort::on_complete). The
// L2 only reads, so the calls come in the order of t that returns_ needs, equal t in the
// order a call at t would give; the entry's ready cycle does not depend on when it is
// pushed, and until then it waits behind the earlier ones and is counted by busy() (its MSHR
// and the queue), so the pops, and what the L2 does in every cycle, are those of a call at t.
//
// returns_ has no consumer: only a push to an empty queue wakes the L2. Behind a head the
// L2 is already due by the cycle that head can be popped (next_active() after every tick
// reads it, and its own push woke the L2), and the entries behind it are popped later.
void L2Cache::on_complete(std::uint64_t id, Ps t) {
  const Cycle ready = clock().cycle_after(t);
  if (returns_.empty()) wake(ready);
  returns_.push_ready(ready, static_cast<std::uint32_t>(id));
}

void L2Cache::on_space(Ps t) {
  waiting_memory_ = false;
  wake(clock().cycle_after(t));
}

// A miss of a line in neither the tags nor the MSHRs: a new MSHR with the L1 as its first
// waiter, whose read leaves after the lookup; false when every MSHR is in use.
inline bool L2Cache::allocate_miss(std::size_t l1, std::uint64_t line, Cycle now) {
  const int e = mshr_.allocate(line, static_cast<std::uint32_t>(l1));
  if (e < 0) return false;
  ++*c_.accesses, ++*c_.misses;
  to_memory_.push(now, static_cast<std::uint32_t>(e));
  return true;
}

// One lookup. Hits and fills both answer after response_delay_, so each L1's fill queue
// receives entries in cycle order. Inlined into its one caller, tick().
inline bool L2Cache::lookup(std::size_t l1, std::uint64_t line, Cycle now) {
  // The line refused last is in neither the tags nor the MSHRs until its own lookup
  // allocates it: only a return installs a line and only for a line with an MSHR, and only a
  // lookup of the line allocates one. A tag miss does not touch the LRU order, so its lookup
  // can go straight to the allocation.
  if (line == refused_line_) {
    if (!allocate_miss(l1, line, now)) return false;
    refused_line_ = kNoLine;
    return true;
  }
  if (tags_.access(line)) {
    ++*c_.accesses, ++*c_.hits;
    l1s_[l1]->fills().push_ready(now + response_delay_, line);
    return true;
  }
  if (const int e = mshr_.find(line); e >= 0) {
    if (!mshr_.add_waiter(e, static_cast<std::uint32_t>(l1))) return false;
    ++*c_.accesses, ++*c_.merged_misses;
    return true;
  }
  if (!allocate_miss(l1, line, now)) {
    refused_line_ = line;
    return false;
  }
  return true;
}

void L2Cache::tick(Cycle now) {
  // Step 1: at most one returning line per cycle: install, answer every merged L1, free.
  if (returns_.ready(now)) {
    const int e = static_cast<int>(returns_.pop());
    const std::uint64_t line = mshr_.line(e);
    // Absent from the tags: lookup() allocates an MSHR only for a line they miss, and only
    // this return installs it.
    tags_.install_absent(line);
    ++*c_.fills;
    // The waiters are read in place, not popped: the release follows, and the entry's next
    // allocate() resets them (a fill push only tells the L1's owner, which looks nothing up).
    for (const std::uint32_t l1 : mshr_.waiters(e)) l1s_[l1]->fills().push_ready(now + response_delay_, line);
    mshr_.release(e);
    note_progress();
    if (blocked_) {
      blocked_ = false;
      *c_.stall_cycles += now - blocked_since_;
    }
  }
  // Step 2: reads whose lookup finished go to memory in order while it accepts them.
  while (!waiting_memory_ && to_memory_.ready(now)) {
    const std::uint32_t e = to_memory_.front();
    read_.addr = mshr_.line(static_cast<int>(e)) * config_.geometry.line_bytes;
    if (!memory_.can_accept(read_.addr, read_.client)) {
      waiting_memory_ = true;
      break;
    }
    read_.id = e;
    memory_.enqueue(read_, clock().ps(now));
    to_memory_.pop();
  }
  // Step 3: one request per bank, L1s round-robin from rr_. Full MSHRs block all lookups
  // until an entry frees (a simple blocking policy; the refused request stays queued).
  if (blocked_) return;
  const std::size_t n = l1s_.size();
  const std::uint32_t bank_mask = config_.geometry.banks - 1;
  std::uint64_t banks_used = 0;
  std::size_t first = n;
  for (std::size_t k = 0, i = rr_; k < n; ++k, i = i + 1 == n ? 0 : i + 1) {
    if (request_ready_[i] > now) continue;
    const std::uint64_t line = request_line_[i];
    const std::uint64_t bank_bit = std::uint64_t{1} << (line & bank_mask);
    if (banks_used & bank_bit) {
      ++*c_.bank_conflicts;
      continue;
    }
    if (!lookup(i, line, now)) {
      ++*c_.stalls;
      blocked_ = true;
      blocked_since_ = now;
      break;
    }
    TimedQueue<std::uint64_t>& q = l1s_[i]->requests();
    q.pop();
    if (q.empty()) {
      request_ready_[i] = kNever;
    } else {
      request_ready_[i] = q.next_ready();
      request_line_[i] = q.front();
    }
    banks_used |= bank_bit;
    if (first == n) first = i;
  }
  if (first != n) rr_ = first + 1 == n ? 0 : first + 1;
}

Cycle L2Cache::next_active() const {
  Cycle n = returns_.next_ready();
  if (!waiting_memory_) n = std::min(n, to_memory_.next_ready());
  if (!blocked_)
    for (const Cycle r : request_ready_) n = std::min(n, r);
  return n;
}

bool L2Cache::busy() const { return mshr_.in_use() != 0 || !returns_.empty() || !to_memory_.empty(); }

void L2Cache::dump(std::ostream& os) const {
  os << "mshrs " << mshr_.in_use() << "/" << mshr_.entries() << ", to memory " << to_memory_.size() << ", returns "
     << returns_.size() << (blocked_ ? ", blocked (MSHRs full)" : "") << (waiting_memory_ ? ", memory full" : "");
}

}  // namespace lvbrt::sim
