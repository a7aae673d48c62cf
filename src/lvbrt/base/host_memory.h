#pragma once
// How much memory this machine offers, for refusing work that cannot fit before starting it
// (a process that outgrows memory is killed without a message, or swaps for hours).

#include <cstdint>
#include <optional>
#include <string>

namespace lvbrt {

/// Installed physical memory; nullopt when the system does not say.
std::optional<std::uint64_t> physical_memory_bytes();

/// Memory a new allocation can use now: the kernel's MemAvailable, capped by the address-space
/// limit (ulimit -v) and a cgroup v2 memory.max; physical memory when MemAvailable is unknown.
std::optional<std::uint64_t> available_memory_bytes();

/// "12.3 GiB" (or MiB below 1 GiB), for messages.
std::string memory_text(std::uint64_t bytes);

}  // namespace lvbrt
