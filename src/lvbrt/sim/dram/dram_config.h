#pragma once
// Structure and policy of the DRAM ([dram] in the configuration). Defaults: the GDDR3 preset
// (tni-simulator.md §1.4, §4).

#include <cstdint>
#include <string>

#include "lvbrt/sim/dram/dram_timing.h"

namespace lvbrt::sim {

struct DramConfig {
  std::uint32_t channels = 8;
  std::uint32_t chips_per_channel = 2;
  std::uint32_t bus_bytes_per_chip = 4;
  std::uint32_t burst_length = 4;
  std::uint32_t data_command_ratio = 2;  ///< DDR
  std::string scheduler = "frfcfs";      ///< a name from scheduler_names()
  std::uint32_t sched_queue = 16;        ///< requests held per channel
  std::uint32_t channel_bit = 8;         ///< channel interleave: bits [channel_bit, ...) mod channels
  std::string map = "RRRR.RRRRRRRR.RRBBBCCC.CCCSSSSS";  ///< per-channel address mask, MSB first
  std::uint32_t extra_latency = 0;       ///< added to every completion (interconnect, ROP); 0 = GDDR3 only
  bool refresh = false;                  ///< all-bank refresh every tREFI (needs tREFI, tRFC)
  DramTiming timing;

  /// Empty when valid, else "key: problem" for the first problem found.
  std::string validate() const;
  /// Peak bytes per DRAM command cycle per channel: atom / max(tCCD, burst cycles).
  double peak_bytes_per_cycle() const;
};

}  // namespace lvbrt::sim
