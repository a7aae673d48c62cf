#pragma once
// Build-internal (kdtree_build.cpp): the split-candidate events of the O(N log N) kd-tree
// build (Wald & Havran 2006, §4) and the per-node lists that hold them.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <new>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "lvbrt/geometry/aabb.h"

namespace lvbrt::kdbuild {

enum EventType : std::uint32_t { kEnd = 0, kPlanar = 1, kStart = 2 };

/// One end of a triangle's (clipped) extent along one axis. 8 bytes: the event lists are
/// the bulk of the build's memory traffic, so the type shares a word with the triangle index
/// (triangle indices fit in 30 bits, as in the node format).
struct Event {
  float pos;
  std::uint32_t tri_and_type;

  static Event make(float pos, std::uint32_t tri, EventType type) { return {pos, (tri << 2) | type}; }
  std::uint32_t tri() const { return tri_and_type >> 2; }
  std::uint32_t type() const { return tri_and_type & 3u; }
  // Wald–Havran order: by position, then end < planar < start. Events equal under this
  // order may appear in any order: the build only counts them and collects their triangles
  // into sets, so the tree does not depend on it.
  bool operator<(const Event& o) const { return pos < o.pos || (pos == o.pos && type() < o.type()); }
};
static_assert(sizeof(Event) == 8);

/// Sorts events into Wald–Havran order (operator<) by a radix sort on (position, type),
/// using `scratch` as the second buffer. For the root's lists (hundreds of thousands of
/// events), where std::sort was a serial tenth of the build. Events equal under operator<
/// may come out in another order than std::sort's, which the build does not depend on.
inline void radix_sort_events(std::span<Event> events, std::vector<Event>& scratch) {
  // The key orders like operator<: the float's bits made monotone (with -0 taken as +0,
  // which operator< treats as equal), then the type in the two low bits. 34 bits, so three
  // passes of 12 bits.
  const auto key = [](const Event& e) {
    const float canonical = e.pos + 0.0f;  // -0 + 0 = +0
    std::uint32_t bits;
    std::memcpy(&bits, &canonical, sizeof bits);
    bits = (bits & 0x80000000u) ? ~bits : bits | 0x80000000u;
    return (std::uint64_t{bits} << 2) | e.type();
  };
  constexpr int kBits = 12, kPasses = 3;
  constexpr std::size_t kBuckets = std::size_t{1} << kBits;
  std::vector<std::array<std::size_t, kBuckets>> counts(kPasses);
  for (auto& c : counts) c.fill(0);
  for (const Event& e : events) {
    const std::uint64_t k = key(e);
    for (int p = 0; p < kPasses; ++p) ++counts[p][(k >> (p * kBits)) & (kBuckets - 1)];
  }
  scratch.resize(events.size());
  std::span<Event> from = events, to = scratch;
  for (int p = 0; p < kPasses; ++p) {
    std::array<std::size_t, kBuckets>& offset = counts[p];
    if (std::find(offset.begin(), offset.end(), events.size()) != offset.end()) continue;  // one bucket: nothing moves
    std::size_t sum = 0;
    for (std::size_t& c : offset) sum += std::exchange(c, sum);
    for (const Event& e : from) to[offset[(key(e) >> (p * kBits)) & (kBuckets - 1)]++] = e;
    std::swap(from, to);
  }
  if (from.data() != events.data()) std::copy(from.begin(), from.end(), events.begin());
}

/// Largest triangle index an Event can hold.
inline constexpr std::size_t kMaxEventTriangle = (std::size_t{1} << 30) - 1;

/// Events being collected per axis, before they are sorted.
using AxisEvents = std::array<std::vector<Event>, 3>;

/// How many events a triangle with extent `box` has on axis k.
inline std::size_t event_count(const Aabbf& box, int k) { return box.lo[k] == box.hi[k] ? 1 : 2; }

/// Appends the events of a triangle whose extent in the node is `box`: a planar event on
/// axes where it is flat, a start and an end elsewhere.
inline void add_events(AxisEvents& ev, std::uint32_t tri, const Aabbf& box) {
  for (int k = 0; k < 3; ++k) {
    if (box.lo[k] == box.hi[k]) {
      ev[k].push_back(Event::make(box.lo[k], tri, kPlanar));
    } else {
      ev[k].push_back(Event::make(box.lo[k], tri, kStart));
      ev[k].push_back(Event::make(box.hi[k], tri, kEnd));
    }
  }
}

/// Allocator whose value-less construct() leaves the element uninitialised, so that
/// resize() does not zero a buffer that is about to be written anyway.
template <class T>
struct UninitializedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <class U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

/// Events of one node, written through pointers after a resize to an upper bound.
using EventBuffer = std::vector<Event, UninitializedAllocator<Event>>;

/// A node's sorted events on the three axes, in one allocation (axis 0, then 1, then 2):
/// one buffer per node instead of three halves the allocator's share of the build.
struct NodeEvents {
  EventBuffer events;
  std::array<std::size_t, 4> begin{};  ///< axis k is events[begin[k], begin[k + 1])
  std::size_t triangles = 0;           ///< how many triangles the events are of

  std::span<const Event> axis(int k) const {
    return std::span<const Event>(events).subspan(begin[k], begin[k + 1] - begin[k]);
  }
  void release() {
    EventBuffer().swap(events);
    begin = {};
    triangles = 0;
  }
};

}  // namespace lvbrt::kdbuild
