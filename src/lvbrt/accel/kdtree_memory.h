#pragma once
// Build-internal (kd-tree build): large buffers on transparent huge pages.
// In a VM a page fault is expensive, and the build writes tens of MB of fresh memory.

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace lvbrt::kdbuild {

/// Asks for the 2 MiB-aligned part of [data, data + bytes) to be backed by transparent huge
/// pages where the system allows it (Linux, "madvise" mode); advice only, errors are harmless.
inline void advise_huge_pages(const void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data, (void)bytes;
#endif
}

/// Sizes the vector `v` to n elements, asking first for its memory to be backed by transparent huge
/// pages where the system allows it (Linux, "madvise" mode). The tree's output arrays and
/// the root's events are megabytes written once; with 4 KiB pages their page faults cost more than writing them
/// (a fault is expensive in a VM), with 2 MiB pages there are a few dozen.
template <class Vector>
void resize_on_huge_pages(Vector& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), n * sizeof(v[0]));
  v.resize(n);
}

}  // namespace lvbrt::kdbuild
