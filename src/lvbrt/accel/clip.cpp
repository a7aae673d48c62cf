#include "lvbrt/accel/clip.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <limits>

namespace lvbrt {

std::size_t clip_triangle(const TriangleVertices& tri, const Aabbd& box, std::array<Vec3d, 9>& out) {
  // Sutherland–Hodgman against the six planes; a convex polygon gains at most one vertex per
  // plane. The polygon moves between two buffers (no copy back per plane), and a plane with
  // every vertex inside is skipped: its pass would reproduce the polygon exactly, so results
  // are bit-identical to clipping against all six, at a fraction of the cost for the build's
  // typical triangle, which crosses one or two of a cell's planes.
  std::array<Vec3d, 9> buffer;
  Vec3d* poly = out.data();
  Vec3d* next = buffer.data();
  poly[0] = Vec3d(tri.a);
  poly[1] = Vec3d(tri.b);
  poly[2] = Vec3d(tri.c);
  std::size_t n = 3;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const double bound = side == 0 ? box.lo[axis] : box.hi[axis];
      std::array<bool, 9> inside;
      std::size_t inside_count = 0;
      for (std::size_t i = 0; i < n; ++i) {
        inside[i] = side == 0 ? poly[i][axis] >= bound : poly[i][axis] <= bound;
        inside_count += inside[i];
      }
      if (inside_count == n) continue;
      if (inside_count == 0) return 0;
      std::size_t m = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t j = i + 1 == n ? 0 : i + 1;
        const Vec3d& p = poly[i];
        const Vec3d& q = poly[j];
        if (inside[i]) next[m++] = p;
        if (inside[i] != inside[j]) {
          const double s = (bound - p[axis]) / (q[axis] - p[axis]);
          Vec3d x = p + (q - p) * s;
          x[axis] = bound;  // exactly on the plane, whatever the rounding of s
          next[m++] = x;
        }
      }
      n = m;
      std::swap(poly, next);
    }
  }
  if (poly != out.data()) std::copy_n(poly, n, out.data());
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
