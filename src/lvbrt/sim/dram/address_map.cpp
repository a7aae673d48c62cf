#include "lvbrt/sim/dram/address_map.h"

#include <stdexcept>

namespace lvbrt::sim {

AddressMap::AddressMap(std::uint32_t channels, std::uint32_t channel_bit, const std::string& mask, std::uint32_t banks)
    : channels_(channels), channel_bit_(channel_bit), pow2_channels_((channels & (channels - 1)) == 0) {
  if (channels == 0) throw std::invalid_argument("channels must be at least 1");
  if (channel_bit >= 40) throw std::invalid_argument("channel_bit must be below 40");
  while ((1u << channel_shift_) < channels) ++channel_shift_;
  // Mask characters from the least significant bit up; '.' only groups digits.
  std::vector<std::uint8_t> field_of_bit;
  for (auto it = mask.rbegin(); it != mask.rend(); ++it) {
    switch (*it) {
      case '.': continue;
      case 'R': field_of_bit.push_back(0); break;
      case 'B': field_of_bit.push_back(1), ++bank_bits_; break;
      case 'C': field_of_bit.push_back(2), ++column_bits_; break;
      case 'S': field_of_bit.push_back(3), ++byte_bits_; break;
      case '0': field_of_bit.push_back(4); break;  // ignored bit
      default: throw std::invalid_argument(std::string("map: unexpected character '") + *it + "' (use R, B, C, S, 0, .)");
    }
  }
  if (field_of_bit.size() > 40) throw std::invalid_argument("map: more than 40 bits");
  if ((1u << bank_bits_) != banks)
    throw std::invalid_argument("map: " + std::to_string(bank_bits_) + " bank bits (B) do not match nbk = " + std::to_string(banks));
  // Contiguous runs per field; the implicit row bits above the mask are the last run. The
  // byte-in-atom field is not part of a location, so decode() needs no run for it.
  std::uint8_t dst[5] = {0, 0, 0, 0, 0};
  for (std::size_t i = 0; i < field_of_bit.size();) {
    std::size_t j = i;
    while (j < field_of_bit.size() && field_of_bit[j] == field_of_bit[i]) ++j;
    const std::uint8_t f = field_of_bit[i];
    if (f != 4 && f != 3) add_run({0, f, static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(j - i), dst[f]});
    dst[f] = static_cast<std::uint8_t>(dst[f] + (j - i));
    i = j;
  }
  const auto top = static_cast<std::uint8_t>(field_of_bit.size());
  add_run({0, 0, top, static_cast<std::uint8_t>(32 - dst[0] < 64 - top ? 32 - dst[0] : 64 - top), dst[0]});
  for (Run& r : runs_) r.mask = r.width >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << r.width) - 1;
  int runs_of[3] = {0, 0, 0};
  Run* const only_run[3] = {&row_, &bank_, &column_};
  for (const Run& r : runs_) {
    ++runs_of[r.field];
    *only_run[r.field] = r;  // a field's first run starts at its bit 0 (dst 0)
  }
  one_run_per_field_ = runs_of[0] <= 1 && runs_of[1] <= 1 && runs_of[2] <= 1;
}

// A run that continues the previous one in both the address and the field (the mask's top
// row bits and the implicit ones above them) extends it: the same bits land in the same place.
void AddressMap::add_run(Run r) {
  if (!runs_.empty()) {
    Run& last = runs_.back();
    if (last.field == r.field && last.src + last.width == r.src && last.dst + last.width == r.dst) {
      last.width = static_cast<std::uint8_t>(last.width + r.width);
      return;
    }
  }
  runs_.push_back(r);
}

DramLocation AddressMap::decode_runs(std::uint32_t channel, std::uint64_t local) const {
  std::uint64_t fields[3] = {0, 0, 0};
  for (const Run& r : runs_) fields[r.field] |= ((local >> r.src) & r.mask) << r.dst;
  return {channel, static_cast<std::uint32_t>(fields[1]), static_cast<std::uint32_t>(fields[0]),
          static_cast<std::uint32_t>(fields[2])};
}

}  // namespace lvbrt::sim
