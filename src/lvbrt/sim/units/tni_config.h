#pragma once
// Configuration of the whole T&I-style simulator (tni-simulator.md §4): the memory system's
// tables (memsys/memory_config.h) plus the units, the frame and the LVB hardware. Defaults are
// the paper's (Table 2, the pipeline latencies of sec. 4.1); keys the paper does not give are
// marked [open] in configs/tni_default.toml and are the only ones calibrated (docs/sim.md).

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "lvbrt/sim/memsys/memory_config.h"

namespace lvbrt::sim {

/// How a frame's rays are fed (tni-simulator.md §2.4).
enum class Schedule : std::uint8_t {
  kTwoPass,      ///< all primary rays, then the shadow pass, caches warm: all = both, shadow = the second
  kInterleaved,  ///< shadow rays enter as their primary results arrive
};

/// The traversal unit's stack (Horn et al. 2007).
enum class StackRestart : std::uint8_t {
  kPushdown,   ///< a short stack; a pop past it restarts at the push-down node
  kRoot,       ///< a short stack; a pop past it restarts at the root
  kFullStack,  ///< no restarts
};

/// Where a leaf's light visibility bits live, and so what reading them costs.
enum class LvbStorage : std::uint8_t {
  kLeafNode,    ///< in the leaf node's count field (up to 8 lights): no extra access
  kListHeader,  ///< a header word before the primitive list: one more LIST read per leaf
};

struct FrameConfig {
  std::uint32_t width = 1920, height = 1080;
  std::uint32_t max_depth = 0;  ///< reflection/refraction generations (0: the paper's runs)
  Schedule schedule = Schedule::kTwoPass;
  bool skip_backfacing_lights = false;  ///< the paper traces one shadow ray per light per hit
};

struct DispatcherConfig {
  std::uint32_t in_fifo = 128, out_fifo = 128;
  std::uint32_t rays_per_cycle = 1;
  std::uint32_t latency = 1;  ///< [open] dispatch to a traversal unit's input
};

struct TrvConfig {
  std::uint32_t latency = 8;
  std::uint32_t short_stack = 4;
  StackRestart restart = StackRestart::kPushdown;
  std::uint32_t ray_slots = 64;  ///< [open] rays a traversal unit holds from dispatch to the shader
};

struct ListConfig {
  std::uint32_t latency = 2;
};

struct IstConfig {
  std::uint32_t latency = 36;
  std::uint32_t triangle_bytes = 48;  ///< Wald's projection record; 64 = padded, never straddles a line
};

struct LvbHardwareConfig {
  LvbStorage storage = LvbStorage::kLeafNode;
};

struct ShaderConfig {
  std::uint32_t latency = 0;           ///< cycles from the output FIFO to a ray's shading
  std::uint32_t results_per_cycle = 1;
};

struct TniConfig {
  MemoryConfig memory;
  FrameConfig frame;
  DispatcherConfig dispatcher;
  TrvConfig trv;
  ListConfig list;
  IstConfig ist;
  LvbHardwareConfig lvb;
  ShaderConfig shader;
};

/// Parses TOML text; every key is optional, unknown keys and invalid values throw InputError
/// "source:line: dotted.key: problem".
TniConfig parse_tni_config(std::string_view text, const std::string& source);
/// Reads and parses a file.
TniConfig load_tni_config(const std::filesystem::path& path);
/// The full configuration in the file's layout.
nlohmann::json to_json(const TniConfig& c);

const char* to_string(Schedule s);
const char* to_string(StackRestart r);
const char* to_string(LvbStorage s);

}  // namespace lvbrt::sim
