#pragma once
// The L2 of one unit type, shared by that type's L1s (tni-simulator.md §3): banked by line
// number, one request per bank per cycle, L1s served round-robin, hit_latency cycles per
// lookup, MSHRs that merge L1 requests for one line; each miss is one memory read of one
// line through the MemoryPort facade.

#include <cstdint>
#include <iosfwd>
#include <vector>

#include "lvbrt/sim/cache/cache_config.h"
#include "lvbrt/sim/cache/cache_stats.h"
#include "lvbrt/sim/cache/l1_cache.h"
#include "lvbrt/sim/cache/mshr_file.h"
#include "lvbrt/sim/cache/tag_array.h"
#include "lvbrt/sim/core/component.h"
#include "lvbrt/sim/core/memory_port.h"
#include "lvbrt/sim/core/timed_queue.h"

namespace lvbrt::sim {

class L2Cache final : public Component, public MemoryClient {
 public:
  /// `hop_latency`: cycles for a fill to travel back to an L1.
  L2Cache(std::string name, ClockDomain clock, const L2Config& config, CacheCounters counters, MemoryPort& memory,
          Cycle hop_latency = 1);

  /// Adds an L1 as a requester (the order of attach() calls is the round-robin order).
  void attach(L1Cache& l1);

  // Component
  void tick(Cycle now) override;
  Cycle next_active() const override;
  bool busy() const override;
  void dump(std::ostream& os) const override;
  /// A push to L1 l1's request queue (the queues name the L2 with a port).
  void on_input(std::uint32_t l1, Cycle ready) override;

  // MemoryClient
  void on_complete(std::uint64_t id, Ps t) override;
  void on_space(Ps t) override;

  const L2Config& config() const { return config_; }
  std::size_t mshrs_in_use() const { return mshr_.in_use(); }
  bool contains(std::uint64_t addr) const { return tags_.contains(addr / config_.geometry.line_bytes); }

 private:
  bool lookup(std::size_t l1, std::uint64_t line, Cycle now);  // false: refused (MSHRs full)
  bool allocate_miss(std::size_t l1, std::uint64_t line, Cycle now);  // false: no free MSHR

  L2Config config_;
  CacheCounters c_;
  MemoryPort& memory_;
  // The read of one line as this client, kept whole: a read to memory sets only its id and
  // address.
  MemRequest read_;
  Cycle response_delay_;  // hit_latency + hop: every answer to an L1 takes this long
  TagArray tags_;
  MshrFile mshr_;
  std::vector<L1Cache*> l1s_;
  // Ready cycle and line of each L1 request queue's head (kNever when empty), kept here so
  // the round-robin scan and a refused or bank-conflicted lookup read no L1's queue.
  std::vector<Cycle> request_ready_;
  std::vector<std::uint64_t> request_line_;
  TimedQueue<std::uint32_t> to_memory_;  // MSHR entries whose read leaves after the lookup
  TimedQueue<std::uint32_t> returns_;    // MSHR entries whose line came back (on_complete wakes)
  std::size_t rr_ = 0;                   // first L1 to consider next cycle
  bool blocked_ = false;                 // MSHRs full: no lookups until one frees
  Cycle blocked_since_ = 0;
  bool waiting_memory_ = false;          // memory refused; wait for on_space
  // The line whose lookup was refused for want of an MSHR last, until its lookup allocates
  // one (kNoLine otherwise): its next lookup skips the tags and the MSHR index.
  static constexpr std::uint64_t kNoLine = ~std::uint64_t{0};
  std::uint64_t refused_line_ = kNoLine;
};

}  // namespace lvbrt::sim
