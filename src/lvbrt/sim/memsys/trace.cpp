#include "lvbrt/sim/memsys/trace.h"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include "lvbrt/base/error.h"
#include "lvbrt/base/file_bytes.h"

namespace lvbrt::sim {
namespace {

bool parse_u64(std::string_view s, std::uint64_t& out) {
  int base = 10;
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) s.remove_prefix(2), base = 16;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out, base);
  return ec == std::errc() && p == s.data() + s.size() && !s.empty();
}

std::string cycle_too_late(std::uint64_t cycle) {
  return "cycle " + std::to_string(cycle) + " is after the latest one a trace may name (2^40 = " + std::to_string(kMaxTraceCycle) + ")";
}

std::string too_many_entries() { return "more than " + std::to_string(kMaxTraceEntries) + " entries (2^32 - 1)"; }

std::vector<TraceEntry> read_text(std::istream& in, const std::string& file, std::uint32_t requesters) {
  std::vector<TraceEntry> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::string_view rest(line);
    std::string_view fields[4];
    int count = 0;
    while (!rest.empty()) {
      const auto start = rest.find_first_not_of(" \t\r");
      if (start == std::string_view::npos) break;
      rest.remove_prefix(start);
      const auto end = rest.find_first_of(" \t\r");
      if (count < 4) fields[count] = rest.substr(0, end);
      ++count;
      rest.remove_prefix(end == std::string_view::npos ? rest.size() : end);
    }
    if (count == 0) continue;
    if (count != 3) throw InputError(FileLoc{file, n}, "expected 'CYCLE REQUESTER ADDRESS', got " + std::to_string(count) + " fields");
    TraceEntry e;
    std::uint64_t req = 0;
    if (!parse_u64(fields[0], e.cycle)) throw InputError(FileLoc{file, n}, "bad cycle '" + std::string(fields[0]) + "'");
    if (!parse_u64(fields[1], req)) throw InputError(FileLoc{file, n}, "bad requester '" + std::string(fields[1]) + "'");
    if (!parse_u64(fields[2], e.addr)) throw InputError(FileLoc{file, n}, "bad address '" + std::string(fields[2]) + "'");
    if (e.cycle > kMaxTraceCycle) throw InputError(FileLoc{file, n}, cycle_too_late(e.cycle));
    if (req >= requesters)
      throw InputError(FileLoc{file, n}, "requester " + std::to_string(req) + " out of range (" + std::to_string(requesters) + " units)");
    e.requester = static_cast<std::uint32_t>(req);
    if (out.size() == kMaxTraceEntries) throw InputError(FileLoc{file, n}, too_many_entries());
    out.push_back(e);
  }
  return out;
}

template <class T>
T get_le(const unsigned char* p) {
  T v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<T>(static_cast<T>(p[i]) << (8 * i));
  return v;
}
template <class T>
void put_le(std::ostream& os, T v) {
  unsigned char b[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));
  os.write(reinterpret_cast<const char*>(b), sizeof b);
}

}  // namespace

std::vector<TraceEntry> read_trace(std::istream& in, const std::string& source, std::uint32_t requesters) {
  char magic[8] = {};
  in.read(magic, 8);
  if (in.gcount() == 8 && std::memcmp(magic, kBinaryTraceMagic, 8) == 0) {
    std::vector<TraceEntry> out;
    unsigned char rec[24];
    for (std::uint64_t i = 0;; ++i) {
      in.read(reinterpret_cast<char*>(rec), sizeof rec);
      if (in.gcount() == 0) break;
      if (in.gcount() != sizeof rec)
        throw InputError(FileLoc{source, 0}, "record " + std::to_string(i) + ": truncated (" + std::to_string(in.gcount()) + " of 24 bytes)");
      TraceEntry e{get_le<std::uint64_t>(rec), get_le<std::uint32_t>(rec + 8), get_le<std::uint64_t>(rec + 16)};
      if (get_le<std::uint32_t>(rec + 12) != 0) throw InputError(FileLoc{source, 0}, "record " + std::to_string(i) + ": flags must be 0");
      if (e.cycle > kMaxTraceCycle) throw InputError(FileLoc{source, 0}, "record " + std::to_string(i) + ": " + cycle_too_late(e.cycle));
      if (e.requester >= requesters)
        throw InputError(FileLoc{source, 0}, "record " + std::to_string(i) + ": requester " + std::to_string(e.requester) +
                                                " out of range (" + std::to_string(requesters) + " units)");
      if (out.size() == kMaxTraceEntries) throw InputError(FileLoc{source, 0}, "record " + std::to_string(i) + ": " + too_many_entries());
      out.push_back(e);
    }
    return out;
  }
  in.clear();
  in.seekg(0);
  return read_text(in, source, requesters);
}

// Streamed, not read whole: a binary trace of 10^8 entries is 2.4 GB.
std::vector<TraceEntry> read_trace(const std::filesystem::path& path, std::uint32_t requesters) {
  require_regular_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(FileLoc{path.string(), 0}, std::string("cannot read trace file: ") + std::strerror(errno));
  return read_trace(in, path.string(), requesters);
}

void write_trace_text(std::ostream& os, const std::vector<TraceEntry>& trace) {
  os << "# lvbrt memory trace: cycle requester address\n";
  char buf[64];
  for (const TraceEntry& e : trace) {
    const int n = std::snprintf(buf, sizeof buf, "%llu %u 0x%llx\n", static_cast<unsigned long long>(e.cycle), e.requester,
                                static_cast<unsigned long long>(e.addr));
    os.write(buf, n);
  }
}

void write_trace_binary(std::ostream& os, const std::vector<TraceEntry>& trace) {
  os.write(kBinaryTraceMagic, 8);
  for (const TraceEntry& e : trace) {
    put_le<std::uint64_t>(os, e.cycle);
    put_le<std::uint32_t>(os, e.requester);
    put_le<std::uint32_t>(os, 0);
    put_le<std::uint64_t>(os, e.addr);
  }
}

std::vector<TraceEntry> make_synthetic(const SyntheticOptions& o) {
  if (o.kind != "stream" && o.kind != "random" && o.kind != "strided")
    throw std::invalid_argument("--synthetic: unknown kind '" + o.kind + "' (stream, random, strided)");
  if (o.requesters == 0) throw std::invalid_argument("--requesters: must be at least 1");
  if (o.access_bytes == 0 || (o.access_bytes & (o.access_bytes - 1))) throw std::invalid_argument("--bytes: must be a power of two");
  const std::uint64_t slice = o.footprint / o.requesters / o.access_bytes * o.access_bytes;
  if (slice == 0) throw std::invalid_argument("--footprint: too small for the requesters and access size");
  if (o.kind == "strided" && (o.stride == 0 || o.stride % o.access_bytes)) throw std::invalid_argument("--stride: must be a positive multiple of --bytes");
  if (o.count > kMaxTraceEntries) throw std::invalid_argument("--count: at most " + std::to_string(kMaxTraceEntries) + " (2^32 - 1)");
  // The last entry is number count - 1, its requester's k = (count - 1) / requesters.
  if (o.count != 0 && o.interval != 0 && (o.count - 1) / o.requesters > kMaxTraceCycle / o.interval)
    throw std::invalid_argument("--interval: the last entry's cycle would pass 2^40 (" + std::to_string(kMaxTraceCycle) + ")");
  std::vector<TraceEntry> out;
  out.reserve(o.count);
  std::uint64_t x = o.seed ? o.seed : 0x9e3779b97f4a7c15ull;
  const std::uint64_t slots = o.footprint / o.access_bytes;
  for (std::uint64_t i = 0; i < o.count; ++i) {
    const auto r = static_cast<std::uint32_t>(i % o.requesters);
    const std::uint64_t k = i / o.requesters;
    const std::uint64_t base = r * slice;
    std::uint64_t addr = 0;
    if (o.kind == "stream") {
      addr = base + (k * o.access_bytes) % slice;
    } else if (o.kind == "strided") {
      addr = base + (k * o.stride) % slice;
    } else {
      x ^= x >> 12, x ^= x << 25, x ^= x >> 27;  // xorshift64*
      addr = ((x * 0x2545f4914f6cdd1dull) >> 11) % slots * o.access_bytes;
    }
    out.push_back({k * o.interval, r, addr});
  }
  return out;
}

}  // namespace lvbrt::sim
