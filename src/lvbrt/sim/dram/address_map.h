#pragma once
// GPGPU-Sim-style address decoding (tni-simulator.md §1.4, §3): the channel comes from the
// address bits at channel_bit and up, modulo the channel count (256 B interleave by default);
// those bits are squeezed out and the rest is split by a mask string into row (R), bank (B),
// column (C) and byte-in-atom (S) fields. Bits above the mask belong to the row.

#include <cstdint>
#include <string>
#include <vector>

namespace lvbrt::sim {

/// Where a byte address lives.
struct DramLocation {
  std::uint32_t channel = 0;
  std::uint32_t bank = 0;
  std::uint32_t row = 0;
  std::uint32_t column = 0;  ///< atom index within the row
};

class AddressMap {
 public:
  /// Throws std::invalid_argument with a message naming the problem for a bad mask.
  AddressMap(std::uint32_t channels, std::uint32_t channel_bit, const std::string& mask, std::uint32_t banks);

  DramLocation decode(std::uint64_t addr) const {
    const std::uint64_t chunk = addr >> channel_bit_;
    const std::uint64_t low = addr & ((std::uint64_t{1} << channel_bit_) - 1);
    std::uint64_t channel, rest;
    if (pow2_channels_) {
      channel = chunk & (channels_ - 1);
      rest = chunk >> channel_shift_;
    } else {
      channel = chunk % channels_;
      rest = chunk / channels_;
    }
    const std::uint64_t local = (rest << channel_bit_) | low;
    if (!one_run_per_field_) return decode_runs(static_cast<std::uint32_t>(channel), local);
    // Each field is one run of the local address (the default map: row, bank and column
    // are contiguous), so a field is one shift and mask, the run loop's only iteration.
    return {static_cast<std::uint32_t>(channel), static_cast<std::uint32_t>((local >> bank_.src) & bank_.mask),
            static_cast<std::uint32_t>((local >> row_.src) & row_.mask),
            static_cast<std::uint32_t>((local >> column_.src) & column_.mask)};
  }
  /// Only the channel field of decode(addr) (what the facade's can_accept needs).
  std::uint32_t channel(std::uint64_t addr) const {
    const std::uint64_t chunk = addr >> channel_bit_;
    return static_cast<std::uint32_t>(pow2_channels_ ? chunk & (channels_ - 1) : chunk % channels_);
  }

  std::uint32_t bank_bits() const { return bank_bits_; }
  std::uint32_t column_bits() const { return column_bits_; }
  std::uint32_t byte_bits() const { return byte_bits_; }

 private:
  struct Run {
    std::uint64_t mask;  // the run's bits, shifted down to bit 0 (width ones)
    std::uint8_t field;  // 0 row, 1 bank, 2 column, 3 byte
    std::uint8_t src, width, dst;
  };
  void add_run(Run r);
  DramLocation decode_runs(std::uint32_t channel, std::uint64_t local) const;  // any map

  std::uint32_t channels_, channel_bit_;
  bool pow2_channels_;
  std::uint32_t channel_shift_ = 0;
  std::vector<Run> runs_;
  // When no field has more than one run: each field's run (mask 0 for a field without bits),
  // which decode() applies directly.
  bool one_run_per_field_ = false;
  Run row_{}, bank_{}, column_{};
  std::uint32_t bank_bits_ = 0, column_bits_ = 0, byte_bits_ = 0;
};

}  // namespace lvbrt::sim
