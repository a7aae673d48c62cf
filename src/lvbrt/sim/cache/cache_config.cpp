#include "lvbrt/sim/cache/cache_config.h"

namespace lvbrt::sim {
namespace {
bool pow2(std::uint64_t v) { return v && (v & (v - 1)) == 0; }
}  // namespace

std::string CacheGeometry::validate() const {
  if (!pow2(line_bytes) || line_bytes < 4 || line_bytes > 4096) return "line: must be a power of two between 4 and 4096";
  if (ways == 0 || ways > 64) return "assoc: must be between 1 and 64";
  if (size_bytes == 0 || size_bytes % (ways * line_bytes) != 0) return "size_kb: must be a multiple of assoc x line";
  if (!pow2(sets())) return "size_kb: size / (assoc x line) must be a power of two (the set count)";
  if (banks == 0 || banks > 64 || !pow2(banks)) return "banks: must be a power of two between 1 and 64";
  if (hit_latency > 10000) return "hit_latency: must be at most 10000";
  return {};
}

std::string L1Config::validate() const {
  if (std::string why = geometry.validate(); !why.empty()) return why;
  if (rab_rows == 0 || rab_rows > 4096) return "rab.rows: must be between 1 and 4096";
  if (rays_per_row == 0 || rays_per_row > 4096) return "rab.rays_per_row: must be between 1 and 4096";
  return {};
}

std::string L2Config::validate() const {
  if (std::string why = geometry.validate(); !why.empty()) return why;
  if (geometry.hit_latency == 0) return "hit_latency: must be at least 1 for an L2";
  if (mshrs == 0 || mshrs > 4096) return "mshrs: must be between 1 and 4096";
  if (mshr_merge == 0 || mshr_merge > 4096) return "mshr_merge: must be between 1 and 4096";
  return {};
}

}  // namespace lvbrt::sim
