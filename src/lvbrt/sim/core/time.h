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
  constexpr explicit ClockDomain(Ps period_ps = 1000) : period_(period_ps), reciprocal_(reciprocal(period_ps)) {}

  /// Period of a clock given in MHz, rounded to the nearest picosecond (800 MHz -> 1250 ps).
  static constexpr ClockDomain from_mhz(std::uint64_t mhz) { return ClockDomain((1'000'000 + mhz / 2) / mhz); }

  constexpr Ps period_ps() const { return period_; }
  /// Time of the edge that starts cycle c.
  constexpr Ps ps(Cycle c) const { return c == kNever ? kNeverPs : c * period_; }
  /// First cycle whose edge is at or after t.
  constexpr Cycle cycle_at_or_after(Ps t) const { return t == kNeverPs ? kNever : (t + period_ - 1) / period_; }
  /// First cycle whose edge is strictly after t: where an event raised at t becomes visible.
  constexpr Cycle cycle_after(Ps t) const { return t == kNeverPs ? kNever : cycle_at_or_before(t) + 1; }

 private:
  // floor(t / period), the last cycle whose edge is at or before t, by a multiply: every
  // completion and room notice converts a time, and a 64-bit division costs tens of host
  // cycles. With r = ceil(2^64 / period), floor(t r / 2^64) = floor(t / period) for every
  // t < r (then t period < 2^64): writing t = q period + x with x < period,
  // t r / 2^64 = q + x / period + t (r - 2^64 / period) / 2^64, and the last term is below
  // t / 2^64 < 1 / period, so the sum stays below q + 1. Later times divide.
  constexpr Cycle cycle_at_or_before(Ps t) const {
    if (t < reciprocal_) return static_cast<Cycle>((static_cast<Wide>(t) * reciprocal_) >> 64);
    return t / period_;
  }
  // ceil(2^64 / period); 0 for a 1 ps period (whose r does not fit), which always divides.
  static constexpr std::uint64_t reciprocal(Ps period) { return period < 2 ? 0 : ~std::uint64_t{0} / period + 1; }
  __extension__ using Wide = unsigned __int128;

  Ps period_;
  std::uint64_t reciprocal_;
};

}  // namespace lvbrt::sim
