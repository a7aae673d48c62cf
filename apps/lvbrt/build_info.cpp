#include "build_info.h"

#include <oneapi/tbb/version.h>
#include <tbb/info.h>

#include <fstream>
#include <thread>

#include "lvbrt/accel/embree_scene.h"
#include "lvbrt/base/version.h"
#include "lvbrt_build_info.h"

namespace lvbrt::cli {
namespace {

// /proc/cpuinfo's first "model name" (x86) or "Model" (ARM) line.
std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (!line.starts_with("model name") && !line.starts_with("Model")) continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::size_t start = line.find_first_not_of(" \t", colon + 1);
    if (start != std::string::npos) return line.substr(start);
  }
  return "unknown";
}

}  // namespace

const char* git_commit() { return LVBRT_GIT_COMMIT; }

std::string compiler_text() {
#if defined(__clang__)
  return "clang " + std::to_string(__clang_major__) + "." + std::to_string(__clang_minor__) + "." +
         std::to_string(__clang_patchlevel__);
#elif defined(__GNUC__)
  return "g++ " + std::to_string(__GNUC__) + "." + std::to_string(__GNUC_MINOR__) + "." + std::to_string(__GNUC_PATCHLEVEL__);
#else
  return "unknown compiler";
#endif
}

std::string version_text() {
  return std::string("lvbrt ") + kVersion + " (commit " + git_commit() + ")\nbuilt with " + compiler_text() +
         "; Embree " + embree_version() + ", oneTBB " + TBB_runtime_version();
}

nlohmann::json json_document(const std::string& schema, int schema_version) {
  return {{"schema", {{"name", schema}, {"version", schema_version}}},
          {"lvbrt", {{"version", kVersion}, {"commit", git_commit()}}}};
}

nlohmann::json host_json() {
  return {{"cpu_model", cpu_model()},
          {"logical_cpus", std::thread::hardware_concurrency()},
          {"usable_cpus", tbb::info::default_concurrency()},
          {"compiler", compiler_text()},
          {"embree", embree_version()},
          {"tbb", TBB_runtime_version()}};
}

}  // namespace lvbrt::cli
