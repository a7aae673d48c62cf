// libFuzzer target for the memory-trace reader (text and binary): any bytes either parse
// into entries within the documented bounds or throw InputError; what parses writes back in
// both formats to the same entries, and a short trace replays under replay_check.h's checks
// through the default memory system and through a tiny one, whose two-entry RAB rows, MSHR
// files and DRAM queue make a few entries enough to stall every level (refusals, retry and
// space notices, blocked L2s). Anything else is a bug.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "lvbrt/base/error.h"
#include "lvbrt/sim/memsys/trace.h"
#include "replay_check.h"

namespace {

constexpr std::size_t kMaxReplayed = 256;

lvbrt::sim::MemoryConfig tiny_config() {
  lvbrt::sim::MemoryConfig c;
  for (lvbrt::sim::UnitTypeMemory& u : c.units) {
    u.count = 2;
    u.l1.geometry.size_bytes = 1024;
    u.l1.rab_rows = 2, u.l1.rays_per_row = 2;
    u.l2.geometry.size_bytes = 4096;
    u.l2.mshrs = 2, u.l2.mshr_merge = 2;
  }
  c.dram.channels = 1;
  c.dram.sched_queue = 2;
  c.dram_mhz = 800;  // the DRAM on its own clock
  return c;
}

std::vector<lvbrt::sim::TraceEntry> read(const std::string& bytes, std::uint32_t units) {
  std::istringstream in(bytes);
  return lvbrt::sim::read_trace(in, "fuzz.trace", units);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lvbrt::sim;
  static const MemoryConfig config;
  const std::uint32_t units = config.total_units();
  std::vector<TraceEntry> trace;
  try {
    trace = read(std::string(reinterpret_cast<const char*>(data), size), units);
  } catch (const lvbrt::InputError&) {
    return 0;  // rejected input is the expected outcome for most bytes
  }
  for (const TraceEntry& e : trace)
    if (e.requester >= units || e.cycle > kMaxTraceCycle) lvbrt::fuzz::fail("an entry outside the documented bounds");
  std::ostringstream text, binary;
  write_trace_text(text, trace);
  write_trace_binary(binary, trace);
  if (read(text.str(), units) != trace) lvbrt::fuzz::fail("the text round trip changed the trace");
  if (read(binary.str(), units) != trace) lvbrt::fuzz::fail("the binary round trip changed the trace");
  if (trace.size() > kMaxReplayed) return 0;
  lvbrt::fuzz::check_replay(config, trace);
  static const MemoryConfig tiny = tiny_config();
  for (TraceEntry& e : trace) e.requester %= tiny.total_units();
  lvbrt::fuzz::check_replay(tiny, trace);
  return 0;
}
