// libFuzzer target for the memory-system configuration (TOML): any text either parses into
// a configuration or throws InputError naming a key; what parses serializes (to_json), and
// when it is small enough to build quickly, a fixed trace replays through it under
// replay_check.h's checks (conservation, no deadlock, --no-skip identity). Anything else is
// a bug: an accepted configuration must simulate.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "lvbrt/base/error.h"
#include "lvbrt/sim/memsys/memory_config.h"
#include "replay_check.h"

namespace {

// Per unit: a miss, two merges into its row, a second line, and a line another unit of
// every type also reads (L2 merges and hits, DRAM row hits and conflicts), then a repeat of
// the first line after a gap (an L1 hit or a refill).
std::vector<lvbrt::sim::TraceEntry> fixed_trace(std::uint32_t units) {
  std::vector<lvbrt::sim::TraceEntry> t;
  for (std::uint32_t u = 0; u < units; ++u) {
    const std::uint64_t base = std::uint64_t{u} << 16;
    for (const std::uint64_t offset : {0u, 8u, 16u, 4096u}) t.push_back({0, u, base + offset});
    t.push_back({0, u, 0x100000 + (u % 4) * 64});
    t.push_back({400, u, base});
  }
  return t;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lvbrt::sim;
  MemoryConfig config;
  try {
    config = parse_memory_config(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.toml");
  } catch (const lvbrt::InputError&) {
    return 0;  // rejected input is the expected outcome for most texts
  }
  (void)to_json(config).dump();
  if (config.total_units() <= 64) lvbrt::fuzz::check_replay(config, fixed_trace(config.total_units()));
  return 0;
}
