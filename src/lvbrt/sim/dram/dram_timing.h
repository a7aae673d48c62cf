#pragma once
// GDDR3 timing as data (style-examples.md §5.4). The defaults are the Samsung K4J52324QH-HC12
// values GPGPU-Sim's QuadroFX5800 config uses (tni-simulator.md §1.4); the preset file
// configs/gddr3_k4j52324qh.toml restates them and a test checks that both agree.

#include <cstdint>
#include <span>

namespace lvbrt::sim {

/// Datasheet timing in DRAM command-clock cycles (tni-simulator.md §1.4 table).
struct DramTiming {
  std::uint32_t nbk = 8;     ///< banks per channel
  std::uint32_t tCCD = 2;    ///< column command to column command
  std::uint32_t tRRD = 8;    ///< ACT to ACT, different banks
  std::uint32_t tRCD = 12;   ///< ACT to RD/WR
  std::uint32_t tRAS = 25;   ///< ACT to PRE
  std::uint32_t tRP = 10;    ///< PRE to ACT
  std::uint32_t tRC = 35;    ///< ACT to ACT, same bank
  std::uint32_t CL = 10;     ///< RD to first data
  std::uint32_t WL = 7;      ///< WR to first data
  std::uint32_t tCDLR = 6;   ///< last write data to RD
  std::uint32_t tWR = 11;    ///< last write data to PRE
  std::uint32_t tFAW = 0;    ///< four-activate window; 0 = off (GPGPU-Sim has none)
  std::uint32_t tREFI = 0;   ///< refresh interval, used only when refresh is on
  std::uint32_t tRFC = 0;    ///< refresh cycle time, used only when refresh is on
};

/// One row of the timing table: the TOML key, the member and what it means.
struct TimingParam {
  const char* name;
  std::uint32_t DramTiming::*member;
  std::uint32_t min;  ///< smallest legal value
  const char* meaning;
};

/// Every timing parameter, in datasheet order. The config loader and the JSON echo use it.
std::span<const TimingParam> timing_params();

/// Quantities derived once from the table, with GPGPU-Sim's formulas (tni-simulator.md §1.4).
struct DerivedTiming {
  std::uint32_t burst_cycles;  ///< data-bus cycles per column command: BL / data_command_ratio
  std::uint32_t tRTW;          ///< RD to WR: CL + BL/2 + 2 - WL
  std::uint32_t tWTR;          ///< WR to RD: WL + BL/2 + tCDLR
  std::uint32_t tWTP;          ///< WR to PRE: WL + BL/2 + tWR
  std::uint32_t tRCDWR;        ///< ACT to WR: tRCD - (WL + 1)
  std::uint32_t tRTP;          ///< RD to PRE: BL/2
  std::uint32_t atom_bytes;    ///< bytes per column command: BL x bus bytes per chip x chips
  std::uint32_t col_to_col;    ///< max(tCCD, burst_cycles): back-to-back column spacing
};

/// The longest one request of `atoms` column commands can keep a channel busy from a bank's
/// worst state, in DRAM cycles: every timing parameter but nbk and tREFI (tRFC included: a
/// refresh in the way), the turnarounds and the columns, added up. An upper bound, not a
/// schedule: the refresh rule in DramConfig::validate and the memory system's watchdog use it.
std::uint64_t worst_request_cycles(const DramTiming& t, const DerivedTiming& d, std::uint64_t atoms);

/// Computes the derived values. BL/2 is the burst's length in command cycles on a DDR bus
/// (data_command_ratio 2), which is how GPGPU-Sim writes it.
DerivedTiming derive_timing(const DramTiming& t, std::uint32_t burst_length, std::uint32_t data_command_ratio,
                            std::uint32_t bus_bytes_per_chip, std::uint32_t chips_per_channel);

}  // namespace lvbrt::sim
