#include "lvbrt/sim/dram/dram_timing.h"

#include <algorithm>
#include <array>

namespace lvbrt::sim {

std::span<const TimingParam> timing_params() {
  static constexpr std::array<TimingParam, 14> kParams{{
      {"nbk", &DramTiming::nbk, 1, "banks per channel"},
      {"tCCD", &DramTiming::tCCD, 1, "column to column"},
      {"tRRD", &DramTiming::tRRD, 0, "ACT to ACT, different banks"},
      {"tRCD", &DramTiming::tRCD, 1, "ACT to RD/WR"},
      {"tRAS", &DramTiming::tRAS, 0, "ACT to PRE"},
      {"tRP", &DramTiming::tRP, 0, "PRE to ACT"},
      {"tRC", &DramTiming::tRC, 0, "ACT to ACT, same bank"},
      {"CL", &DramTiming::CL, 1, "RD to data"},
      {"WL", &DramTiming::WL, 1, "WR to data"},
      {"tCDLR", &DramTiming::tCDLR, 0, "last write data to read"},
      {"tWR", &DramTiming::tWR, 0, "last write data to PRE"},
      {"tFAW", &DramTiming::tFAW, 0, "four-activate window (0 = off)"},
      {"tREFI", &DramTiming::tREFI, 0, "refresh interval (refresh = true only)"},
      {"tRFC", &DramTiming::tRFC, 0, "refresh cycle time (refresh = true only)"},
  }};
  return kParams;
}

DerivedTiming derive_timing(const DramTiming& t, std::uint32_t burst_length, std::uint32_t data_command_ratio,
                            std::uint32_t bus_bytes_per_chip, std::uint32_t chips_per_channel) {
  DerivedTiming d{};
  d.burst_cycles = burst_length / data_command_ratio;
  const std::uint32_t half_bl = burst_length / 2;
  d.tRTW = t.CL + half_bl + 2 > t.WL ? t.CL + half_bl + 2 - t.WL : 0;
  d.tWTR = t.WL + half_bl + t.tCDLR;
  d.tWTP = t.WL + half_bl + t.tWR;
  d.tRCDWR = t.tRCD > t.WL + 1 ? t.tRCD - (t.WL + 1) : 0;
  d.tRTP = half_bl;
  d.atom_bytes = burst_length * bus_bytes_per_chip * chips_per_channel;
  d.col_to_col = std::max(t.tCCD, d.burst_cycles);
  return d;
}

std::uint64_t worst_request_cycles(const DramTiming& t, const DerivedTiming& d, std::uint64_t atoms) {
  std::uint64_t cycles = std::uint64_t{d.tRTW} + d.tWTR + d.tWTP + d.burst_cycles + atoms * d.col_to_col;
  for (const TimingParam& p : timing_params())
    if (p.member != &DramTiming::nbk && p.member != &DramTiming::tREFI) cycles += t.*p.member;
  return cycles;
}

}  // namespace lvbrt::sim
