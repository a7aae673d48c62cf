#include "lvbrt/accel/clip.h"

#include <cmath>
#include <limits>

namespace lvbrt {

std::size_t clip_triangle(const TriangleVertices& tri, const Aabbd& box, std::array<Vec3d, 9>& out) {
  std::array<Vec3d, 9> buffer;
  std::size_t n = 3;
  out[0] = Vec3d(tri.a);
  out[1] = Vec3d(tri.b);
  out[2] = Vec3d(tri.c);
  // Sutherland–Hodgman against the six planes; a convex polygon gains at most one vertex per plane.
  for (int axis = 0; axis < 3 && n > 0; ++axis) {
    for (int side = 0; side < 2 && n > 0; ++side) {
      const double bound = side == 0 ? box.lo[axis] : box.hi[axis];
      const auto inside = [&](const Vec3d& p) { return side == 0 ? p[axis] >= bound : p[axis] <= bound; };
      std::size_t m = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const Vec3d& p = out[i];
        const Vec3d& q = out[(i + 1) % n];
        const bool pin = inside(p), qin = inside(q);
        if (pin) buffer[m++] = p;
        if (pin != qin) {
          const double s = (bound - p[axis]) / (q[axis] - p[axis]);
          Vec3d x = p + (q - p) * s;
          x[axis] = bound;  // exactly on the plane, whatever the rounding of s
          buffer[m++] = x;
        }
      }
      n = m;
      for (std::size_t i = 0; i < n; ++i) out[i] = buffer[i];
    }
  }
  return n;
}

namespace {

float round_down(double d) {
  float f = static_cast<float>(d);
  return f > d ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}
float round_up(double d) {
  float f = static_cast<float>(d);
  return f < d ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

}  // namespace

Aabbf clipped_bounds(const TriangleVertices& tri, const Aabbf& box) {
  std::array<Vec3d, 9> poly;
  const Aabbd dbox{Vec3d(box.lo), Vec3d(box.hi)};
  const std::size_t n = clip_triangle(tri, dbox, poly);
  Aabbf out;
  if (n == 0) return out;
  Aabbd b;
  for (std::size_t i = 0; i < n; ++i) b.extend(poly[i]);
  for (int k = 0; k < 3; ++k) {
    out.lo[k] = std::max(round_down(b.lo[k]), box.lo[k]);
    out.hi[k] = std::min(round_up(b.hi[k]), box.hi[k]);
  }
  return out;
}

}  // namespace lvbrt
