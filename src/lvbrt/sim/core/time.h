#pragma once
// Simulated time (tni-simulator.md §2.3): one integer picosecond time base shared by all clock
// domains, so a 1 GHz core and an 800 MHz DRAM need no fractions.

#include <cstdint>
#include <limits>

namespace lvbrt::sim {

/// Absolute simulated time in picoseconds.
using Ps = std::uint64_t;
/// A cycle count in one clock domain (cycle c starts at c * period_ps).
using Cycle = std::uint64_t;

/// "No work scheduled" for next_active() and queue heads.
inline constexpr Cycle kNever = std::numeric_limits<Cycle>::max();
inline constexpr Ps kNeverPs = std::numeric_limits<Ps>::max();

/// A clock: its period in picoseconds. Edges are at integer multiples of the period.
class ClockDomain {
 public:
  constexpr explicit ClockDomain(Ps period_ps = 1000) : period_(period_ps) {}

  /// Period of a clock given in MHz, rounded to the nearest picosecond (800 MHz -> 1250 ps).
  static constexpr ClockDomain from_mhz(std::uint64_t mhz) { return ClockDomain((1'000'000 + mhz / 2) / mhz); }

  constexpr Ps period_ps() const { return period_; }
  /// Time of the edge that starts cycle c.
  constexpr Ps ps(Cycle c) const { return c == kNever ? kNeverPs : c * period_; }
  /// First cycle whose edge is at or after t.
  constexpr Cycle cycle_at_or_after(Ps t) const { return t == kNeverPs ? kNever : (t + period_ - 1) / period_; }
  /// First cycle whose edge is strictly after t: where an event raised at t becomes visible.
  constexpr Cycle cycle_after(Ps t) const { return t == kNeverPs ? kNever : t / period_ + 1; }

 private:
  Ps period_;
};

}  // namespace lvbrt::sim
