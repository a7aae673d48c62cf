#pragma once
// Watertight ray–triangle intersection (Woop, Benthin, Wald, "Watertight Ray/Triangle
// Intersection", JCGT 2(1), 2013): rays through a shared edge or vertex hit at least one of
// the triangles that share it, never none. Two-sided.

#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

#include "lvbrt/geometry/aabb.h"
#include "lvbrt/geometry/ray.h"
#include "lvbrt/geometry/vec.h"

namespace lvbrt {

/// The three corners of a world-space triangle, as acceleration structures store them.
struct TriangleVertices {
  Vec3f a, b, c;

  Aabbf bounds() const {
    Aabbf box;
    box.extend(a);
    box.extend(b);
    box.extend(c);
    return box;
  }
};

/// Per-ray constants of the watertight test: the axis permutation that makes dir's largest
/// component z, and the shear that maps dir onto +z.
struct WatertightRay {
  Vec3f org;
  int kx = 0, ky = 1, kz = 2;
  float sx = 0, sy = 0, sz = 1;

  explicit WatertightRay(const Ray& ray) : org(ray.org) {
    const Vec3f& d = ray.dir;
    const float ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
    kz = ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2);
    kx = kz == 2 ? 0 : kz + 1;
    ky = kx == 2 ? 0 : kx + 1;
    if (d[kz] < 0) std::swap(kx, ky);  // keep the winding of the projected triangle
    sx = d[kx] / d[kz];
    sy = d[ky] / d[kz];
    sz = 1.0f / d[kz];
  }
};

/// Result of a successful test: distance and barycentrics of b (u) and c (v).
struct TriangleHit {
  float t = 0, u = 0, v = 0;
};

/// True (and `hit` filled) when the ray hits the triangle at t in [tmin, tmax].
inline bool intersect_watertight(const WatertightRay& r, const TriangleVertices& tri, float tmin,
                                 float tmax, TriangleHit& hit) {
  // Plain arrays so that the per-ray axis permutation is an indexed load, not a branch.
  const float A[3] = {tri.a.x - r.org.x, tri.a.y - r.org.y, tri.a.z - r.org.z};
  const float B[3] = {tri.b.x - r.org.x, tri.b.y - r.org.y, tri.b.z - r.org.z};
  const float C[3] = {tri.c.x - r.org.x, tri.c.y - r.org.y, tri.c.z - r.org.z};
  const float ax = A[r.kx] - r.sx * A[r.kz], ay = A[r.ky] - r.sy * A[r.kz];
  const float bx = B[r.kx] - r.sx * B[r.kz], by = B[r.ky] - r.sy * B[r.kz];
  const float cx = C[r.kx] - r.sx * C[r.kz], cy = C[r.ky] - r.sy * C[r.kz];
  float u = cx * by - cy * bx;
  float v = ax * cy - ay * cx;
  float w = bx * ay - by * ax;
  // Exactly zero edge functions are recomputed in double, which decides the edge consistently
  // for both triangles sharing it.
  if (u == 0.0f || v == 0.0f || w == 0.0f) {
    u = static_cast<float>(double(cx) * by - double(cy) * bx);
    v = static_cast<float>(double(ax) * cy - double(ay) * cx);
    w = static_cast<float>(double(bx) * ay - double(by) * ax);
  }
  if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) return false;
  const float det = u + v + w;
  if (det == 0.0f) return false;
  const float az = r.sz * A[r.kz], bz = r.sz * B[r.kz], cz = r.sz * C[r.kz];
  const float t_scaled = u * az + v * bz + w * cz;
  const float inv_det = 1.0f / det;
  const float t = t_scaled * inv_det;
  if (!(t >= tmin && t <= tmax)) return false;
  hit.t = t;
  hit.u = v * inv_det;
  hit.v = w * inv_det;
  return true;
}

}  // namespace lvbrt
