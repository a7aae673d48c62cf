#pragma once
// Cache geometry and the per-level knobs (tni-simulator.md §3, §4; Table 2 of the paper).

#include <cstdint>
#include <string>

namespace lvbrt::sim {

/// Size, associativity, line and timing of one cache.
struct CacheGeometry {
  std::uint32_t size_bytes = 8 * 1024;
  std::uint32_t ways = 2;
  std::uint32_t line_bytes = 64;
  std::uint32_t hit_latency = 0;  ///< cycles; the L1's is folded into the unit pipeline (0)
  std::uint32_t banks = 1;        ///< L2 only: one access per bank per cycle

  std::uint32_t sets() const { return size_bytes / (ways * line_bytes); }
  /// Empty when valid, else "key: problem".
  std::string validate() const;
};

/// An L1 and its ray accumulation buffer (the L1's MSHR file).
struct L1Config {
  CacheGeometry geometry;
  std::uint32_t rab_rows = 16;      ///< MSHR rows, each tagged by one line
  std::uint32_t rays_per_row = 8;   ///< requesters parked per row
  std::string validate() const;
};

/// An L2 shared by the L1s of one unit type.
struct L2Config {
  CacheGeometry geometry{128 * 1024, 2, 64, 10, 4};
  std::uint32_t mshrs = 64;
  std::uint32_t mshr_merge = 16;  ///< L1 requests merged into one MSHR at most
  std::string validate() const;
};

}  // namespace lvbrt::sim
