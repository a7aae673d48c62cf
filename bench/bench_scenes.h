#pragma once
// Where the benchmarks find the shared scenes: $LVBRT_SCENES, default ../shared/scenes beside
// the project (the same rule as the tests).

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

namespace lvbrt::bench {

inline std::filesystem::path scenes_root() {
  if (const char* env = std::getenv("LVBRT_SCENES"); env && *env) return env;
  return std::filesystem::path(LVBRT_SOURCE_DIR) / ".." / "shared" / "scenes";
}

/// The path of `spec` (relative to the scenes root, or "builtin:NAME" as is); a missing file
/// marks the benchmark skipped with the path and gives nullopt.
inline std::optional<std::string> scene_path(benchmark::State& state, const std::string& spec) {
  if (spec.starts_with("builtin:")) return spec;
  const std::string path = (scenes_root() / spec).string();
  if (std::filesystem::exists(path)) return path;
  state.SkipWithError(("scene not found: " + path).c_str());
  return std::nullopt;
}

}  // namespace lvbrt::bench
