#pragma once
// The per-unit L1 whose MSHR file is the ray accumulation buffer (tni-simulator.md §3;
// [REC] T&I): a miss parks the requester in the row tagged with the missing line, later
// misses to that line join the row without a new request, and when the line arrives the
// row's requesters are replayed one per cycle. The unit never blocks on a miss; it is told
// Stall when the row or the buffer is full and is sent a retry notice when that may change.
//
// A row's replay is scheduled as a whole when it starts: its tokens go onto the response
// queue at once, ready one cycle apart, so the L1 is ticked only when a line arrives and
// when a row's last replay frees it, not once per replayed requester.
//
// Either the engine ticks the cache (a component like any other) or its owner does
// (set_owner): then the owner brings it up to date with catch_up() before it uses it, and the
// cache asks the owner for a visit when a fill arrives. Only the owner ever looks at an L1's
// state, and everything a tick produces for it is ready a cycle later, so running the ticks
// late, in the owner's next visit, gives the per-cycle result (catch_up() has the argument)
// and spares the engine one component per unit.

#include <algorithm>
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "lvbrt/sim/cache/cache_config.h"
#include "lvbrt/sim/cache/cache_stats.h"
#include "lvbrt/sim/cache/mshr_file.h"
#include "lvbrt/sim/cache/tag_array.h"
#include "lvbrt/sim/core/component.h"
#include "lvbrt/sim/core/timed_queue.h"

namespace lvbrt::sim {

/// Outcome of a lookup (tni-simulator.md §2.2 CachePort).
enum class AccessResult : std::uint8_t { kHit, kMiss, kMergedMiss, kStall };
const char* access_result_name(AccessResult r);

/// Parked requesters as the L1 hands them back: the owner's tokens token, token + 1, ...,
/// token + count - 1, parked by lookups in the cycles parked, parked + 1, ... (the owner's
/// latency needs the cycle, and the L1 has it at hand). A unit's lookups of one line in
/// consecutive cycles with consecutive tokens, the common case of a row's requesters, are
/// one run, so parking, replaying and answering them costs one step per run, not per
/// requester.
struct ParkedRun {
  std::uint32_t token;
  std::uint32_t count;
  Cycle parked;
};

// Aligned to a host cache line, so the state every owner visit reads (declared first, below)
// starts on one whatever the heap gives: with malloc's 16-byte alignment the rate on L1 hits
// moved by about 3 % with the objects' placement (docs/sim.md "Round 9").
class alignas(64) L1Cache final : public Component {
 public:
  /// `hop_latency`: cycles for a request to reach the L2 (>= 1).
  L1Cache(std::string name, ClockDomain clock, const L1Config& config, CacheCounters counters, Cycle hop_latency = 1);

  /// One lookup by the owning unit in cycle `now` (at most one per cycle). A hit's data is
  /// ready at now + hit_latency; Miss and MergedMiss park `token`, which comes back on
  /// responses() (in a run, with now) when the line arrives; Stall changes nothing except the stall counters and
  /// promises a notice on retries() once a retry may succeed.
  AccessResult access(std::uint64_t addr, std::uint32_t token, Cycle now) {
    const std::uint64_t line = addr >> line_shift_;
    // Most lookups join the row missed last (see waiting_line_); that case is inlined into
    // the owner's loop, everything else (including a full waiting row) is look_up's.
    if (line == waiting_line_ && park(waiting_row_, token, now, 1)) {
      ++*c_.accesses, ++*c_.merged_misses;
      return AccessResult::kMergedMiss;
    }
    return look_up(line, token, now);
  }

  /// A lookup of `addr` will come: the host may fetch its tag set now (a hint for owners that
  /// know their next addresses early; changes nothing simulated).
  void prefetch(std::uint64_t addr) const { tags_.prefetch(addr >> line_shift_); }
  /// The line number of a byte address.
  std::uint64_t line_of(std::uint64_t addr) const { return addr >> line_shift_; }
  /// Right after access() returned Miss, until this cache's next tick: how many lookups of
  /// that line would still join its row (MergedMiss) before one would Stall.
  std::uint32_t missed_row_room() const { return rays_per_row_ - row_parked_[static_cast<std::size_t>(waiting_row_)]; }
  /// Right after access() returned Miss, until this cache's next tick: the owner's next
  /// `count` lookups, all of that line, with the tokens first_token, first_token + 1, ... in
  /// the cycles first_cycle, first_cycle + 1, ... (count <= missed_row_room()). Each joins the
  /// row, exactly as `count` calls of access() would (MergedMiss, access() merging into the
  /// row missed last), in one call.
  void join_missed_row(std::uint32_t first_token, Cycle first_cycle, std::uint32_t count) {
    park(waiting_row_, first_token, first_cycle, count);
    *c_.accesses += count, *c_.merged_misses += count;
  }

  /// Line requests to the L2 (line numbers); the L2 is their consumer.
  TimedQueue<std::uint64_t>& requests() { return requests_; }
  const TimedQueue<std::uint64_t>& requests() const { return requests_; }
  /// Lines delivered by the L2; this cache is their consumer.
  TimedQueue<std::uint64_t>& fills() { return fills_; }
  /// Replayed tokens for the owner, one per cycle: a run's tokens are ready one cycle apart
  /// from the run's ready cycle, each run starting after the one before it has ended.
  TimedQueue<ParkedRun>& responses() { return responses_; }
  const TimedQueue<ParkedRun>& responses() const { return responses_; }
  /// Retry notices after a Stall (the value means nothing); a notice costs the owner no cycle.
  /// Separate from responses() because a started row's tokens are queued ahead of time.
  TimedQueue<std::uint8_t>& retries() { return retries_; }
  const TimedQueue<std::uint8_t>& retries() const { return retries_; }

  /// Set by the fill source (the L2): a fill it pushes in its tick at cycle t is ready no
  /// earlier than t + lead, and its ticks in a cycle come before the owner's. 0 (the default)
  /// promises nothing beyond the one-cycle queue delay.
  void set_fill_lead(Cycle lead) { fill_lead_ = lead; }
  /// Called by the owner in cycle now, after this cache's tick for now: the first cycle after
  /// now at which this cache's state may change other than by the owner's own accesses (a
  /// fill, a replay end). Until then a lookup's result depends only on the owner's earlier
  /// lookups, so the owner may make its next lookups, for cycles before this one, at once.
  Cycle quiet_until(Cycle now) const { return quiet_with(now + 1 + fill_lead_); }
  /// quiet_until() with the fill part from fill_promise(): an owner that uses it must also
  /// end its lookups at each Miss's own earliest fill, c + miss_fill_lead() for a Miss in
  /// cycle c (the promise counts only the requests sent so far).
  Cycle quiet_until_promised(Cycle now) const { return quiet_with(fill_promise(now)); }
  /// Called by the owner in cycle now: no fill that is not queued yet is ready before this
  /// cycle, as long as the owner sends no new request. Every fill answers one request of this
  /// cache (an L2 hit answers the request looked up, a return each request merged into its
  /// MSHR), once, so when every request sent has had its fill installed (awaiting_fill_ == 0)
  /// none can come at all (kNever); otherwise the L2's lead bounds it (now + 1 + fill lead).
  Cycle fill_promise(Cycle now) const { return awaiting_fill_ == 0 ? kNever : now + 1 + fill_lead_; }
  /// A request sent by a Miss in cycle c is answered no earlier than c + miss_fill_lead():
  /// the L2 sees it from c + hop (the request queue's delay), looks it up then or later, and
  /// pushes its fill (at the lookup for a hit, at the line's return for a miss) with the lead.
  Cycle miss_fill_lead() const { return requests_.delay() + fill_lead_; }

  /// Makes `owner` (the unit using this cache) responsible for ticking it: the fill queue
  /// names the owner as its consumer with `port`, so a fill pushed with ready cycle f calls
  /// owner.on_input(port, f), and the owner must visit by f + 1, the first cycle at which
  /// the fill's tick can produce anything for it. The cache must not be added to the engine
  /// as well (Engine::add_passive lists it).
  void set_owner(Component& owner, std::uint32_t port) { fills_.set_consumer(&owner, port); }
  /// Runs, in order, every tick the engine would have given this cache up to and including
  /// cycle `now` (the owner calls it first in each of its visits). Exact because nothing but
  /// the owner reads the state a tick changes (tags, rows, response and retry queues; the
  /// L2 only pushes fills, whose queue holds at most one per row in use, and pops requests,
  /// which only the owner's lookups push), and what a tick in cycle c queues for the owner is
  /// ready at c + 1 at the earliest: an owner that catches up before every lookup and visits
  /// no later than owner_visit() sees what it would have seen. The order of the ticks and
  /// their cycles are the engine's: the next one is at next_active(), and never twice in one
  /// cycle. A tick moved past a lookup of the owner's cannot happen: the lookup's visit
  /// catches up first, and a lookup never moves a tick earlier (it can only move the
  /// replaying row's end later, which the engine's earlier tick at the old end saw as a
  /// tick without work).
  ///
  /// The owner may also run ticks ahead, catch_up(x) for an x after the present cycle now,
  /// when it makes no lookup in the cycles up to x and x <= ahead_limit(now): a tick at c
  /// reads only this cache's state, the owner's lookups before c and the fills ready by c,
  /// and before fill_promise(now) only the fills already queued can be ready (the L2
  /// pushes in its ticks with its lead, and only fills that answer requests sent). What
  /// such a tick produces is queued for the owner with its own cycles, and nothing else
  /// sees it.
  void catch_up(Cycle now) {
    for (Cycle c = next_tick(); c <= now; c = next_tick()) tick(c);
  }
  /// The last cycle whose tick the owner may run ahead in cycle now (see catch_up()): the
  /// cycle before fill_promise(now), kNever when no fill can come (the owner makes no lookup,
  /// so sends no request, in the cycles it runs ahead).
  Cycle ahead_limit(Cycle now) const { return awaiting_fill_ == 0 ? kNever : now + fill_lead_; }
  /// The owner's latest next visit: the cycle after this cache's next tick (kNever if none).
  Cycle owner_visit() const {
    const Cycle c = next_tick();
    return c == kNever ? kNever : c + 1;
  }

  void tick(Cycle now) override;
  Cycle next_active() const override {  // inline: catch_up() and owner_visit() ask it in every owner visit
    const Cycle fill = fills_.next_ready();
    return replaying_ >= 0 && replay_end_ < fill ? replay_end_ : fill;
  }
  bool busy() const override;
  void dump(std::ostream& os) const override;

  const L1Config& config() const { return config_; }
  std::size_t rows_in_use() const { return rab_.in_use(); }
  bool contains(std::uint64_t addr) const { return tags_.contains(addr / config_.geometry.line_bytes); }

 private:
  Cycle quiet_with(Cycle fill_promise) const {  // quiet_until() given the earliest fill not queued yet
    const Cycle fill = std::min(fills_.next_ready(), fill_promise);
    return replaying_ >= 0 && replay_end_ < fill ? replay_end_ : fill;
  }
  AccessResult look_up(std::uint64_t line, std::uint32_t token, Cycle now);  // access() but the merge into waiting_row_
  AccessResult allocate_row(std::uint64_t line, std::uint32_t token, Cycle now);  // a miss without a row: allocate or stall
  AccessResult stall(Cycle now);  // a refused lookup: counted, the owner promised a notice
  void notify_retry(Cycle now);
  void start_replay(int row, Cycle first);  // queues every waiter of `row`, one per cycle from `first`
  bool park(int row, std::uint32_t token, Cycle now, std::uint32_t count);  // tokens token.. in cycles now..; false when they do not fit
  Cycle next_tick() const { return std::max(next_active(), after_last_tick_); }  // as the engine would give it

  // Declared in order of use: what every owner visit (catch_up, quiet_until, owner_visit) and
  // lookup reads comes first, together, so that a visit touches few host cache lines (48
  // caches' state does not stay in the host's L1 between two visits of one requester).
  TimedQueue<std::uint64_t> fills_;
  int replaying_ = -1;      // the row whose tokens are queued; freed at replay_end_
  // Requests sent whose fill has not been installed yet (the rows not yet filled): with none,
  // no fill can come (fill_promise()). Here, in the padding after replaying_.
  std::uint32_t awaiting_fill_ = 0;
  Cycle replay_end_ = 0;    // cycle of its last replay
  Cycle after_last_tick_ = 0;   // the cycle after the last tick (0 before the first)
  Cycle fill_lead_ = 0;
  // The line of the row last allocated, while it waits for its fill (kNoLine otherwise): the
  // one line whose lookup skips the tags and the RAB index.
  static constexpr std::uint64_t kNoLine = ~std::uint64_t{0};
  std::uint64_t waiting_line_ = kNoLine;
  int waiting_row_ = -1;
  std::uint32_t line_shift_;
  std::uint32_t rays_per_row_;
  // The line whose lookup found no free row last, until a lookup allocates one for it
  // (kNoLine otherwise): its retry skips the tags and the RAB index.
  std::uint64_t refused_line_ = kNoLine;
  TimedQueue<ParkedRun> responses_;
  TimedQueue<std::uint8_t> retries_;
  TimedQueue<std::uint64_t> requests_;
  // The rows' waiters are runs; how many requesters each row has parked since it was allocated,
  // the number rays_per_row bounds, is kept beside them.
  std::vector<std::uint32_t> row_parked_;
  BasicMshrFile<ParkedRun> rab_;
  CacheCounters c_;
  TagArray tags_;
  // Filled rows waiting for the replaying one, in fill order: a list through the rows (a row
  // waits at most once), from replay_head_ to replay_tail_ (-1: none).
  std::vector<int> replay_next_;
  int replay_head_ = -1, replay_tail_ = -1;
  bool stalled_ = false;
  Cycle stall_since_ = 0;
  L1Config config_;
};

// Inline: access() and join_missed_row() park in the owner's lookup loop. A row's requesters
// stay in parking order whether they extend its newest run or start a new one.
inline bool L1Cache::park(int row, std::uint32_t token, Cycle now, std::uint32_t count) {
  std::uint32_t& parked = row_parked_[static_cast<std::size_t>(row)];
  if (parked + count > rays_per_row_) return false;
  parked += count;
  if (rab_.waiting(row) != 0) {
    ParkedRun& newest = rab_.newest_waiter(row);
    if (newest.token + newest.count == token && newest.parked + newest.count == now) {
      newest.count += count;
      return true;
    }
  }
  // A row holds rays_per_row waiters and every run at least one requester: there is room.
  rab_.add_waiter(row, {token, count, now});
  return true;
}

// The lookup paths are inline: every lookup that does not join the row missed last takes
// one of them (a hit, a miss, a stall), and in the owner's loop the call was a measurable
// part of each.
inline AccessResult L1Cache::allocate_row(std::uint64_t line, std::uint32_t token, Cycle now) {
  const int row = rab_.allocate(line, {token, 1, now});
  if (row < 0) {
    refused_line_ = line;
    return stall(now);
  }
  refused_line_ = kNoLine;
  row_parked_[static_cast<std::size_t>(row)] = 1;
  ++*c_.accesses, ++*c_.misses;
  ++awaiting_fill_;
  requests_.push(now, line);
  waiting_line_ = line, waiting_row_ = row;
  return AccessResult::kMiss;
}

inline AccessResult L1Cache::look_up(std::uint64_t line, std::uint32_t token, Cycle now) {
  // A unit's next lookups usually go to the line it missed last: until that line's fill it
  // cannot be in the tags (only its fill installs it) and its row is allocated, not yet
  // filled or replaying, so neither the tags nor the RAB index need looking up. access()
  // has merged into the row already if it had room.
  if (line == waiting_line_) return stall(now);
  // The line refused last for want of a free row (the owner retries it after the notice) is
  // in neither the tags nor the RAB until its own lookup allocates a row: only a fill
  // installs a line and only for a line with a row. A tag miss changes no LRU state.
  if (line == refused_line_) return allocate_row(line, token, now);
  if (tags_.access(line)) {
    ++*c_.accesses, ++*c_.hits;
    return AccessResult::kHit;
  }
  int row = rab_.find(line);
  if (row >= 0) {
    if (!park(row, token, now, 1)) return stall(now);
    ++*c_.accesses, ++*c_.merged_misses;
    // Joining the row that is replaying (its line was evicted again meanwhile): the waiter
    // is replayed right after the row's last queued one, which moves the row's end. Its
    // earlier waiters were all queued when it started, so the new one is its only run.
    if (row == replaying_) {
      ++replay_end_;
      responses_.push_ready(replay_end_ + 1, rab_.pop_waiter(row));
      ++*c_.replays;
    }
    return AccessResult::kMergedMiss;
  }
  return allocate_row(line, token, now);
}

inline AccessResult L1Cache::stall(Cycle now) {
  ++*c_.stalls;
  if (!stalled_) stalled_ = true, stall_since_ = now;
  return AccessResult::kStall;
}

}  // namespace lvbrt::sim
