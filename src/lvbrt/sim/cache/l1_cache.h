#pragma once
// The per-unit L1 whose MSHR file is the ray accumulation buffer (tni-simulator.md §3;
// [REC] T&I): a miss parks the requester in the row tagged with the missing line, later
// misses to that line join the row without a new request, and when the line arrives the
// row's requesters are replayed one per cycle. The unit never blocks on a miss; it is told
// Stall when the row or the buffer is full and is sent a retry notice when that may change.

#include <cstdint>
#include <deque>
#include <iosfwd>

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

/// Token sent on the response queue after a Stall, when a retry may succeed.
inline constexpr std::uint32_t kRetryToken = 0xffffffffu;

class L1Cache final : public Component {
 public:
  /// `hop_latency`: cycles for a request to reach the L2 (>= 1).
  L1Cache(std::string name, ClockDomain clock, const L1Config& config, CacheCounters counters, Cycle hop_latency = 1);

  /// One lookup by the owning unit in cycle `now` (at most one per cycle). A hit's data is
  /// ready at now + hit_latency; Miss and MergedMiss park `token`, which comes back on
  /// responses() when the line arrives; Stall changes nothing except the stall counters and
  /// promises a kRetryToken on responses() once a retry may succeed.
  AccessResult access(std::uint64_t addr, std::uint32_t token, Cycle now);

  /// Line requests to the L2 (line numbers); the L2 is their consumer.
  TimedQueue<std::uint64_t>& requests() { return requests_; }
  const TimedQueue<std::uint64_t>& requests() const { return requests_; }
  /// Lines delivered by the L2; this cache is their consumer.
  TimedQueue<std::uint64_t>& fills() { return fills_; }
  /// Replayed tokens and retry notices for the owner; set the owner with set_consumer().
  TimedQueue<std::uint32_t>& responses() { return responses_; }
  const TimedQueue<std::uint32_t>& responses() const { return responses_; }

  void tick(Cycle now) override;
  Cycle next_active() const override;
  bool busy() const override;
  void dump(std::ostream& os) const override;

  const L1Config& config() const { return config_; }
  std::size_t rows_in_use() const { return rab_.in_use(); }
  bool contains(std::uint64_t addr) const { return tags_.contains(addr / config_.geometry.line_bytes); }

 private:
  void notify_retry(Cycle now);

  L1Config config_;
  CacheCounters c_;
  std::uint32_t line_shift_;
  TagArray tags_;
  MshrFile rab_;
  TimedQueue<std::uint64_t> requests_, fills_;
  TimedQueue<std::uint32_t> responses_;
  std::deque<int> replay_;  // filled rows, in fill order, each replaying its requesters
  bool stalled_ = false;
  Cycle stall_since_ = 0;
  Cycle now_ = 0;
};

}  // namespace lvbrt::sim
