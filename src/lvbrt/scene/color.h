#pragma once

namespace lvbrt {

/// Linear RGB colour. Components are usually in [0,1] but lights and ambient may exceed 1.
struct Rgb {
  float r = 0, g = 0, b = 0;

  friend constexpr bool operator==(const Rgb&, const Rgb&) = default;
  constexpr Rgb& operator+=(const Rgb& o) { r += o.r; g += o.g; b += o.b; return *this; }
  friend constexpr Rgb operator+(Rgb a, const Rgb& o) { return a += o; }
  friend constexpr Rgb operator*(const Rgb& a, const Rgb& o) { return {a.r * o.r, a.g * o.g, a.b * o.b}; }
  friend constexpr Rgb operator*(const Rgb& a, float s) { return {a.r * s, a.g * s, a.b * s}; }
  friend constexpr Rgb operator*(float s, const Rgb& a) { return a * s; }
};

/// The largest component (a secondary ray's weight is compared with min_weight by it).
constexpr float max_component(const Rgb& c) { return c.r > c.g ? (c.r > c.b ? c.r : c.b) : (c.g > c.b ? c.g : c.b); }

}  // namespace lvbrt
