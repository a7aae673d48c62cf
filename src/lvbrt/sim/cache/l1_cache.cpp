#include "lvbrt/sim/cache/l1_cache.h"

#include <cassert>
#include <ostream>

namespace lvbrt::sim {

const char* access_result_name(AccessResult r) {
  switch (r) {
    case AccessResult::kHit: return "hit";
    case AccessResult::kMiss: return "miss";
    case AccessResult::kMergedMiss: return "merged";
    case AccessResult::kStall: return "stall";
  }
  return "?";
}

namespace {
std::uint32_t log2u(std::uint32_t v) {
  std::uint32_t s = 0;
  while ((1u << s) < v) ++s;
  return s;
}
}  // namespace

// Queue sizes follow from the buffer: every row sends one request and gets one fill, and
// at most rows x rays_per_row tokens (and one retry notice per Stall) can be waiting for the
// owner, so none of these queues can overflow.
L1Cache::L1Cache(std::string name, ClockDomain clock, const L1Config& config, CacheCounters counters, Cycle hop_latency)
    : Component(std::move(name), clock),
      fills_(config.rab_rows, 1),
      line_shift_(log2u(config.geometry.line_bytes)),
      rays_per_row_(config.rays_per_row),
      responses_(std::size_t{config.rab_rows} * config.rays_per_row + 2, 1),
      retries_(std::size_t{config.rab_rows} * config.rays_per_row + 2, 1),
      requests_(config.rab_rows, hop_latency),
      row_parked_(config.rab_rows, 0),
      rab_(config.rab_rows, config.rays_per_row),
      c_(counters),
      tags_(config.geometry.sets(), config.geometry.ways),
      replay_next_(config.rab_rows, -1),
      config_(config) {
  fills_.set_consumer(this);
}

void L1Cache::notify_retry(Cycle now) {
  if (!stalled_) return;
  stalled_ = false;
  *c_.stall_cycles += now + 1 - stall_since_;  // the retry happens next cycle
  retries_.push(now, 0);
}

// Replaying one waiter per cycle from `first` is fixed once the row starts, so all its tokens
// are queued now with the cycles the per-cycle replay would give them. Inlined into tick(),
// which starts every row (natively its call cost about 1 % of stream and random).
[[gnu::always_inline]] inline void L1Cache::start_replay(int row, Cycle first) {
  replaying_ = row;
  assert(rab_.waiting(row) > 0 && responses_.size() + rab_.waiting(row) <= responses_.capacity());
  Cycle ready = first + 1;
  for (const ParkedRun& run : rab_.take_waiters(row)) {
    responses_.push_ready(ready, run);
    ready += run.count;
  }
  const auto n = static_cast<std::uint32_t>(ready - (first + 1));
  *c_.replays += n;
  replay_end_ = first + n - 1;
  note_progress();
}

void L1Cache::tick(Cycle now) {
  after_last_tick_ = now + 1;
  // Step 1: install at most one arriving line and queue its row for replay.
  if (fills_.ready(now)) {
    const std::uint64_t line = fills_.pop();
    // Absent from the tags: a row is allocated only for a line they miss, a line has at most
    // one row, and only that row's fill installs it.
    tags_.install_absent(line);
    ++*c_.fills;
    --awaiting_fill_;
    const int row = rab_.find(line);
    assert(row >= 0 && "a fill always answers one of this cache's rows");
    if (line == waiting_line_) waiting_line_ = kNoLine;
    notify_retry(now);  // the line is present now: a refused lookup may hit
    // Step 2: a filled row starts replaying when none is, else it waits its turn. Between
    // ticks no filled row waits while none replays (a row's end starts the next one), so the
    // row that just filled is the one to start.
    if (replaying_ < 0)
      start_replay(row, now);
    else
      (replay_tail_ >= 0 ? replay_next_[static_cast<std::size_t>(replay_tail_)] : replay_head_) = row, replay_tail_ = row;
  }
  // The replaying row is freed with its last replay and the next filled row starts in the
  // following cycle.
  if (replaying_ >= 0 && replay_end_ == now) {
    rab_.release(replaying_);
    replaying_ = -1;
    notify_retry(now);
    if (replay_head_ >= 0) {
      const int row = replay_head_;
      replay_head_ = replay_next_[static_cast<std::size_t>(row)];
      if (replay_head_ < 0) replay_tail_ = -1;
      replay_next_[static_cast<std::size_t>(row)] = -1;
      start_replay(row, now + 1);
    }
  }
}

bool L1Cache::busy() const {
  return rab_.in_use() != 0 || !requests_.empty() || !fills_.empty() || !responses_.empty() || !retries_.empty();
}

void L1Cache::dump(std::ostream& os) const {
  std::size_t waiting = 0;
  for (int row = replay_head_; row >= 0; row = replay_next_[static_cast<std::size_t>(row)]) ++waiting;
  os << "rab rows " << rab_.in_use() << "/" << rab_.entries() << ", replaying " << waiting + (replaying_ >= 0)
     << ", requests "
     << requests_.size() << ", fills " << fills_.size() << ", responses " << responses_.size()
     << (stalled_ ? ", owner stalled" : "");
}

}  // namespace lvbrt::sim
