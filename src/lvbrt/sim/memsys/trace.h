#pragma once
// Memory traces for `lvbrt sim-mem` (format in docs/sim.md): entries of (cycle, requester,
// address). Requester = unit index (trv, then list, then ist); a requester issues its entries
// in file order, each no earlier than its cycle.
//
// Text: one entry per line, "CYCLE REQUESTER ADDRESS" (address decimal or 0x-hex), '#' starts
// a comment, blank lines are ignored.
// Binary: the 8 bytes "LVBTRC1\n", then little-endian records of 24 bytes:
// u64 cycle, u32 requester, u32 flags (must be 0), u64 address.

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace lvbrt::sim {

struct TraceEntry {
  std::uint64_t cycle = 0;
  std::uint32_t requester = 0;
  std::uint64_t addr = 0;
  bool operator==(const TraceEntry&) const = default;
};

inline constexpr char kBinaryTraceMagic[9] = "LVBTRC1\n";

/// The latest cycle an entry may name: 2^40 (about 18 simulated minutes at 1 GHz). Times are
/// integer picoseconds in 64 bits, so at the slowest core clock ([clock] core_mhz = 1, a
/// 10^6 ps period) a later cycle would overflow them; readers and generators reject it.
inline constexpr std::uint64_t kMaxTraceCycle = std::uint64_t{1} << 40;
/// The most entries a trace may hold: the replay numbers them with 32-bit tokens.
inline constexpr std::uint64_t kMaxTraceEntries = 0xffff'ffffu;

/// Reads either format (told apart by the magic). Throws InputError with file:line (text)
/// or the record index (binary) for malformed entries, requesters >= `requesters`, cycles
/// after kMaxTraceCycle and more than kMaxTraceEntries entries.
std::vector<TraceEntry> read_trace(const std::filesystem::path& path, std::uint32_t requesters);
/// The same from a stream (which must be seekable), `source` naming it in errors.
std::vector<TraceEntry> read_trace(std::istream& in, const std::string& source, std::uint32_t requesters);
void write_trace_text(std::ostream& os, const std::vector<TraceEntry>& trace);
void write_trace_binary(std::ostream& os, const std::vector<TraceEntry>& trace);

/// Knobs of the synthetic generators.
struct SyntheticOptions {
  std::string kind = "stream";      ///< "stream", "random" or "strided"
  std::uint64_t count = 100000;     ///< entries
  std::uint64_t seed = 1;           ///< random only
  std::uint64_t stride = 4096;      ///< strided only: bytes between a requester's accesses
  std::uint32_t requesters = 48;    ///< units 0..requesters-1 take entries round-robin
  std::uint32_t access_bytes = 8;   ///< bytes per access (a kd-tree node)
  std::uint64_t footprint = 1u << 28;  ///< bytes of address space, split evenly among requesters
  std::uint64_t interval = 0;       ///< cycles between a requester's entries (0: as fast as accepted)
};

/// The three synthetic patterns: requester r owns [r, r+1) x footprint/requesters; its k-th
/// access is at base + k x access_bytes (stream), base + k x stride (strided, wrapping in the
/// slice) or a uniformly random access_bytes-aligned address in the whole footprint (random,
/// xorshift64* from `seed`). Throws std::invalid_argument naming the bad knob (also when
/// the last entry's cycle would pass kMaxTraceCycle, or count kMaxTraceEntries).
std::vector<TraceEntry> make_synthetic(const SyntheticOptions& o);

}  // namespace lvbrt::sim
