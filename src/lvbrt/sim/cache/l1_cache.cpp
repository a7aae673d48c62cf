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
// at most rows x rays_per_row tokens (plus one retry notice) can be waiting for the owner,
// so none of these queues can overflow.
L1Cache::L1Cache(std::string name, ClockDomain clock, const L1Config& config, CacheCounters counters, Cycle hop_latency)
    : Component(std::move(name), clock),
      config_(config),
      c_(counters),
      line_shift_(log2u(config.geometry.line_bytes)),
      tags_(config.geometry.sets(), config.geometry.ways),
      rab_(config.rab_rows, config.rays_per_row),
      requests_(config.rab_rows, hop_latency),
      fills_(config.rab_rows, 1),
      responses_(std::size_t{config.rab_rows} * config.rays_per_row + 2, 1) {
  fills_.set_consumer(this);
}

AccessResult L1Cache::access(std::uint64_t addr, std::uint32_t token, Cycle now) {
  const std::uint64_t line = addr >> line_shift_;
  if (tags_.access(line)) {
    ++*c_.accesses, ++*c_.hits;
    return AccessResult::kHit;
  }
  int row = rab_.find(line);
  if (row >= 0) {
    if (rab_.add_waiter(row, token)) {
      ++*c_.accesses, ++*c_.merged_misses;
      return AccessResult::kMergedMiss;
    }
  } else if ((row = rab_.allocate(line)) >= 0) {
    rab_.add_waiter(row, token);
    ++*c_.accesses, ++*c_.misses;
    requests_.push(now, line);
    return AccessResult::kMiss;
  }
  ++*c_.stalls;
  if (!stalled_) stalled_ = true, stall_since_ = now;
  return AccessResult::kStall;
}

void L1Cache::notify_retry(Cycle now) {
  if (!stalled_) return;
  stalled_ = false;
  *c_.stall_cycles += now + 1 - stall_since_;  // the retry happens next cycle
  responses_.push(now, kRetryToken);
}

void L1Cache::tick(Cycle now) {
  now_ = now;
  // Step 1: install at most one arriving line and queue its row for replay.
  if (fills_.ready(now)) {
    const std::uint64_t line = fills_.pop();
    tags_.fill(line);
    ++*c_.fills;
    const int row = rab_.find(line);
    assert(row >= 0 && "a fill always answers one of this cache's rows");
    replay_.push_back(row);
    notify_retry(now);  // the line is present now: a refused lookup may hit
  }
  // Step 2: replay one parked requester; a drained row is freed.
  if (!replay_.empty()) {
    const int row = replay_.front();
    assert(responses_.can_push());
    responses_.push(now, rab_.pop_waiter(row));
    ++*c_.replays;
    note_progress();
    if (rab_.waiting(row) == 0) {
      rab_.release(row);
      replay_.pop_front();
      notify_retry(now);
    }
  }
}

Cycle L1Cache::next_active() const {
  if (!replay_.empty()) return now_ + 1;
  return fills_.next_ready();
}

bool L1Cache::busy() const {
  return rab_.in_use() != 0 || !requests_.empty() || !fills_.empty() || !responses_.empty();
}

void L1Cache::dump(std::ostream& os) const {
  os << "rab rows " << rab_.in_use() << "/" << rab_.entries() << ", replaying " << replay_.size() << ", requests "
     << requests_.size() << ", fills " << fills_.size() << ", responses " << responses_.size()
     << (stalled_ ? ", owner stalled" : "");
}

}  // namespace lvbrt::sim
