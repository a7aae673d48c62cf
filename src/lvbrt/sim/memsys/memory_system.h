#pragma once
// The whole memory system of tni-simulator.md §2.1/§3 wired up: one L1 (+RAB) per unit, one
// L2 per unit type shared by that type's L1s, all L2s on one DRAM, in one engine. Units are
// numbered trv 0..23, list 24..35, ist 36..47 (with the default counts).

#include <memory>
#include <string>
#include <vector>

#include "lvbrt/sim/cache/l1_cache.h"
#include "lvbrt/sim/cache/l2_cache.h"
#include "lvbrt/sim/core/engine.h"
#include "lvbrt/sim/core/stats.h"
#include "lvbrt/sim/dram/dram.h"
#include "lvbrt/sim/memsys/memory_config.h"

namespace lvbrt::sim {

class MemorySystem {
 public:
  /// Builds and registers everything; the engine ticks the L2s, then the DRAM, then what
  /// is added after (the units). The L1s are the units': a unit model must make itself
  /// their owner (L1Cache::set_owner) and catch them up before it uses them.
  explicit MemorySystem(const MemoryConfig& config);
  ~MemorySystem();

  const MemoryConfig& config() const { return config_; }
  Engine& engine() { return engine_; }
  const Engine& engine() const { return engine_; }
  StatsRegistry& stats() { return stats_; }
  const StatsRegistry& stats() const { return stats_; }
  ClockDomain core_clock() const { return core_; }
  ClockDomain dram_clock() const { return dram_clock_; }

  std::size_t units() const { return l1s_.size(); }
  L1Cache& l1(std::size_t unit) { return *l1s_[unit]; }
  /// Unit type index (0 trv, 1 list, 2 ist) of a unit.
  std::size_t unit_type(std::size_t unit) const { return unit_type_[unit]; }
  L2Cache& l2(std::size_t type) { return *l2s_[type]; }
  Dram& dram() { return *dram_; }

  /// True when nothing is outstanding anywhere (RABs, MSHRs, queues, DRAM).
  bool quiescent() const;
  /// Computes the end-of-run gauges (DRAM bandwidth, utilization, latency, hit rates).
  void finalize(Ps end);

 private:
  MemoryConfig config_;
  ClockDomain core_, dram_clock_;
  StatsRegistry stats_;
  Engine engine_;
  std::unique_ptr<Dram> dram_;
  std::vector<std::unique_ptr<L2Cache>> l2s_;
  std::vector<std::unique_ptr<L1Cache>> l1s_;
  std::vector<std::size_t> unit_type_;
};

}  // namespace lvbrt::sim
