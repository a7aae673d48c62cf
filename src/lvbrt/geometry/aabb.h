#pragma once

#include <limits>

#include "lvbrt/geometry/vec.h"

namespace lvbrt {

/// Axis-aligned box. Default-constructed boxes are empty (min > max) and grow by union.
template <class T>
struct Aabb {
  Vec3<T> lo{std::numeric_limits<T>::infinity(), std::numeric_limits<T>::infinity(),
             std::numeric_limits<T>::infinity()};
  Vec3<T> hi{-std::numeric_limits<T>::infinity(), -std::numeric_limits<T>::infinity(),
             -std::numeric_limits<T>::infinity()};

  constexpr bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  constexpr void extend(const Vec3<T>& p) {
    lo = min(lo, p);
    hi = max(hi, p);
  }
  constexpr void extend(const Aabb& b) {
    lo = min(lo, b.lo);
    hi = max(hi, b.hi);
  }
  constexpr Vec3<T> extent() const { return hi - lo; }
  constexpr Vec3<T> center() const { return (lo + hi) * T(0.5); }
  constexpr bool contains(const Vec3<T>& p) const {
    return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z &&
           p.z <= hi.z;
  }
  friend constexpr bool operator==(const Aabb&, const Aabb&) = default;
};

using Aabbf = Aabb<float>;
using Aabbd = Aabb<double>;

}  // namespace lvbrt
