#include "lvbrt/base/host_memory.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>

namespace lvbrt {

std::optional<std::uint64_t> physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return std::nullopt;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

std::optional<std::uint64_t> available_memory_bytes() {
  std::optional<std::uint64_t> bytes;
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  std::uint64_t kib = 0;
  while (meminfo >> key >> kib) {
    if (key == "MemAvailable:") {
      bytes = kib * 1024;
      break;
    }
    meminfo.ignore(256, '\n');
  }
  if (!bytes) bytes = physical_memory_bytes();
  if (!bytes) return std::nullopt;
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    bytes = std::min<std::uint64_t>(*bytes, limit.rlim_cur);
  std::ifstream cgroup("/sys/fs/cgroup/memory.max");  // "max" when unlimited: not a number
  if (std::uint64_t max = 0; cgroup >> max) bytes = std::min(*bytes, max);
  return bytes;
}

std::string memory_text(std::uint64_t bytes) {
  char buf[32];
  const double gib = static_cast<double>(bytes) / double(1u << 30);
  if (gib >= 1)
    std::snprintf(buf, sizeof buf, "%.1f GiB", gib);
  else
    std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / double(1u << 20));
  return buf;
}

}  // namespace lvbrt
