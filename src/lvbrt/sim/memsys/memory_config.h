#pragma once
// Configuration of the memory system (tni-simulator.md §4, the memory subset): clocks, the
// L1 + ray accumulation buffer of each unit type, the L2 of each type, the interconnect hop,
// the DRAM and the engine knobs. Defaults are the paper's Table 2 caches and the GDDR3
// preset; `[open]` values in §4 are kept as given there.

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "lvbrt/sim/cache/cache_config.h"
#include "lvbrt/sim/dram/dram_config.h"

namespace lvbrt::sim {

/// One unit type (trv, list, ist): how many units, their L1s and the shared L2.
struct UnitTypeMemory {
  std::string name;
  std::uint32_t count = 0;
  L1Config l1;
  L2Config l2;
};

struct MemoryConfig {
  std::uint32_t core_mhz = 1000;
  std::uint32_t dram_mhz = 1000;  ///< [open] the paper says 1 GHz; GPGPU-Sim's config 800
  std::array<UnitTypeMemory, 3> units = default_units();
  std::uint32_t hop_latency = 1;  ///< L1 <-> L2 travel, core cycles
  DramConfig dram;
  bool skip_idle = true;
  /// Core cycles without progress before abort; MemorySystem raises it to four times the
  /// longest stretch without progress the configuration allows (quiet_stretch_ps()).
  std::uint64_t watchdog_cycles = 1'000'000;

  /// Total units over all types; requesters of a trace are numbered trv, then list, then ist.
  std::uint32_t total_units() const;
  /// About how many bytes of host memory a MemorySystem built from this configuration
  /// allocates: its tag arrays, ray accumulation buffers, MSHR files and queues (within a
  /// factor of two, a test checks; the trace and its replay state come on top). Lets a
  /// driver refuse a configuration the machine cannot hold before building it.
  std::uint64_t host_bytes() const;
  /// An upper bound on how long a run that moves can go without a progress note (an answer,
  /// a replay start, an L2 fill, a DRAM slot freed), in picoseconds: one request's worst path
  /// through an idle system, every DRAM timing parameter, turnaround and extra_latency added
  /// up (a bank's worst state, a refresh in the way), plus its core-side hops and lookups.
  /// While requests wait behind others, those others make progress, so a longer quiet
  /// stretch is a hang. With slow DRAM timing, a large extra_latency or a DRAM clock much
  /// slower than the core, it passes the default watchdog.
  std::uint64_t quiet_stretch_ps() const;
  /// Table 2: TRV x24 8 KB 2-way / L2 128 KB 2-way; LIST x12 4 KB / 32 KB; IST x12 16 KB 4-way / 128 KB.
  static std::array<UnitTypeMemory, 3> default_units();
};

/// Parses TOML text; every key is optional (absent keys keep their defaults), unknown keys
/// and invalid values throw InputError naming the dotted key, with `source`:line.
MemoryConfig parse_memory_config(std::string_view text, const std::string& source);
class TomlReader;
/// Reads extra keys of a unit type's table ([trv], [list], [ist]) for a larger configuration
/// that shares this layout (sim/units); called with the type index, before the table's own
/// keys are checked for unknown ones.
using UnitKeys = std::function<void(std::size_t type, TomlReader& table)>;
/// Reads the memory system's tables of `root` (through its reader `r`, which the caller
/// finishes after reading its own tables) into `c`.
void read_memory_config(const toml::table& root, TomlReader& r, MemoryConfig& c, const UnitKeys& unit_keys);
/// The checks across tables (line sizes, at least one unit); InputError naming `source`.
void check_memory_config(const MemoryConfig& c, const std::string& source);

/// Reads and parses a file (InputError when unreadable).
MemoryConfig load_memory_config(const std::filesystem::path& path);
/// The full configuration, in the same key layout as the TOML file.
nlohmann::json to_json(const MemoryConfig& c);

}  // namespace lvbrt::sim
