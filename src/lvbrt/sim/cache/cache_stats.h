#pragma once
// Counters of one cache level and unit type, shared by every cache of that type
// (registered once as "<level>.<type>.<name>", e.g. l1.trv.hits).

#include <cstdint>
#include <string>

#include "lvbrt/sim/core/stats.h"

namespace lvbrt::sim {

struct CacheCounters {
  std::uint64_t* accesses;       ///< accepted lookups (hits + misses + merged misses)
  std::uint64_t* hits;
  std::uint64_t* misses;         ///< new MSHR/RAB entries: one request each to the next level
  std::uint64_t* merged_misses;  ///< misses that joined an entry for the same line
  std::uint64_t* stalls;         ///< lookups refused (entry or file full)
  std::uint64_t* stall_cycles;   ///< cycles requesters waited after a refusal
  std::uint64_t* replays;        ///< L1: parked requesters answered from a row
  std::uint64_t* bank_conflicts; ///< L2: requests that waited because their bank was taken
  std::uint64_t* fills;          ///< lines installed

  static CacheCounters registered(StatsRegistry& stats, const std::string& prefix) {
    return {&stats.counter(prefix + ".accesses", "accepted lookups"),
            &stats.counter(prefix + ".hits", "lookups that found the line"),
            &stats.counter(prefix + ".misses", "misses that sent a request down"),
            &stats.counter(prefix + ".merged_misses", "misses merged into an outstanding entry"),
            &stats.counter(prefix + ".stalls", "lookups refused because an entry or the file was full"),
            &stats.counter(prefix + ".stall_cycles", "cycles spent waiting after refusals"),
            &stats.counter(prefix + ".replays", "parked requesters answered (L1)"),
            &stats.counter(prefix + ".bank_conflicts", "requests delayed by a busy bank (L2)"),
            &stats.counter(prefix + ".fills", "lines installed")};
  }
};

}  // namespace lvbrt::sim
