#pragma once
// Watertight ray–triangle intersection (Woop, Benthin, Wald, "Watertight Ray/Triangle
// Intersection", JCGT 2(1), 2013): rays through a shared edge or vertex hit at least one of
// the triangles that share it, never none. Two-sided.

#include <algorithm>
#include <array>
#include <limits>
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
  Vec3f org, dir;  // dir only for the double-precision refinement of t
  int kx = 0, ky = 1, kz = 2;
  float sx = 0, sy = 0, sz = 1;

  explicit WatertightRay(const Ray& ray) : org(ray.org), dir(ray.dir) {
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

/// Bound on the rounding error of the watertight test's t: |t - t_exact| <= the result, for the
/// exact intersection of the stored ray and triangle (+inf when the determinant itself is
/// uncertain). The method of Pharr, Jakob and Humphreys, "Physically Based Rendering" 3rd ed.,
/// sec. 3.9.6 (forward error bounds of each step); docs/render.md "Exact segment ends" derives
/// it for this code's operations. `eps` is the unit roundoff of the arithmetic the test ran in
/// (2^-24 float, 2^-53 double); templated so that the packet test evaluates the same operations
/// per lane, with `abs` and `max` the type's own.
/// p*: |A[kx]| + |sx A[kz]| per corner (the sheared x before rounding), q*: the same for y;
/// x*, y*, z*: the sheared corners; u, v, w: edge functions; t: the computed t.
template <class T, class S, class Abs, class Max>
inline T watertight_t_error(T pa, T pb, T pc, T qa, T qb, T qc, T xa, T xb, T xc, T ya, T yb, T yc, T za, T zb, T zc,
                            T u, T v, T w, T t, T inv_det, S eps, Abs abs, Max max) {
  const S g2 = 2 * eps / (1 - 2 * eps), g3 = 3 * eps / (1 - 3 * eps), g5 = 5 * eps / (1 - 5 * eps);
  const T dx = g5 * max(max(pa, pb), pc);  // a sheared x: A's rounding, sx's, the product's, the difference's
  const T dy = g5 * max(max(qa, qb), qc);
  const T mx = max(max(abs(xa), abs(xb)), abs(xc));
  const T my = max(max(abs(ya), abs(yb)), abs(yc));
  const T mz = max(max(abs(za), abs(zb)), abs(zc));  // a z: three roundings, g3 mz
  const T de = 2 * (mx * dy + my * dx) + 2 * g2 * mx * my;  // one edge function
  const T su = abs(u) + abs(v) + abs(w);
  const T dd = 3 * de + g2 * su;  // det = u + v + w
  const T det = abs(u + v + w);
  const T at = abs(t);
  // t = sum u_i z_i / sum u_i moves by sum du_i (z_i - t) / det under errors du_i in the edge
  // functions (numerator and denominator share them), so the corners' spread around t counts,
  // not their size; the z's own rounding, the three products and two sums add 2 g3 su mz; the
  // sum in det, the reciprocal and the product 3 g2 |t|. The exact det is at least det - dd,
  // which is more than det / 2 when the margin below holds: 2 |inv_det| stands for the division.
  const T spread = max(max(abs(za - t), abs(zb - t)), abs(zc - t));
  // Twice the first-order bound: covers the second-order terms and the bound's own rounding.
  const T bound = 2 * ((3 * de * spread + 2 * g3 * su * mz) * (2 * abs(inv_det)) + 3 * g2 * at);
  const T uncertain = T{} + std::numeric_limits<S>::infinity();  // a scalar or every lane
  return det > 4 * dd ? bound : uncertain;  // det's sign and size certain (twice the margin needed)
}

/// The watertight test's t recomputed in double, with its error bound: corners and origin
/// converted exactly, the shear from the unrounded direction. err is +inf when even double
/// cannot size the determinant. Given the float test's finite bound for the same ray and
/// triangle, err is taken as that times 2^-26 instead of being evaluated: the bound is the
/// same expression with eps 2^-53 for 2^-24 (2^-29), over magnitudes that differ from the
/// float ones only by the float margin's det >= 3/4 det_float and a spread around t larger by
/// at most float_bound, which the margin keeps within another factor 2 (docs/DECISIONS.md).
struct RefinedT {
  double t, err;
};
[[gnu::noinline]] inline RefinedT watertight_t_double(const WatertightRay& r, const TriangleVertices& tri,
                                                     float float_bound = std::numeric_limits<float>::infinity()) {
  const double A[3] = {double(tri.a.x) - r.org.x, double(tri.a.y) - r.org.y, double(tri.a.z) - r.org.z};
  const double B[3] = {double(tri.b.x) - r.org.x, double(tri.b.y) - r.org.y, double(tri.b.z) - r.org.z};
  const double C[3] = {double(tri.c.x) - r.org.x, double(tri.c.y) - r.org.y, double(tri.c.z) - r.org.z};
  const double dz = r.dir[r.kz];
  const double sx = r.dir[r.kx] / dz, sy = r.dir[r.ky] / dz;
  const double sa = sx * A[r.kz], ta = sy * A[r.kz], sb = sx * B[r.kz], tb = sy * B[r.kz], sc = sx * C[r.kz],
               tc = sy * C[r.kz];
  const double ax = A[r.kx] - sa, ay = A[r.ky] - ta;
  const double bx = B[r.kx] - sb, by = B[r.ky] - tb;
  const double cx = C[r.kx] - sc, cy = C[r.ky] - tc;
  const double u = cx * by - cy * bx, v = ax * cy - ay * cx, w = bx * ay - by * ax;
  const double az = A[r.kz] / dz, bz = B[r.kz] / dz, cz = C[r.kz] / dz;
  const double t = (u * az + v * bz + w * cz) / (u + v + w);
  if (float_bound < std::numeric_limits<float>::infinity()) return {t, double(float_bound) * 0x1p-26};
  const double err = watertight_t_error(
      std::abs(A[r.kx]) + std::abs(sa), std::abs(B[r.kx]) + std::abs(sb), std::abs(C[r.kx]) + std::abs(sc),
      std::abs(A[r.ky]) + std::abs(ta), std::abs(B[r.ky]) + std::abs(tb), std::abs(C[r.ky]) + std::abs(tc), ax, bx,
      cx, ay, by, cy, az, bz, cz, u, v, w, t, 1 / (u + v + w), 0x1p-53, [](double x) { return std::abs(x); },
      [](double x, double y) { return std::max(x, y); });
  return {t, err};
}

/// Result of a successful test: distance, its rounding-error bound (|t - t_exact| <= err), and
/// barycentrics of b (u) and c (v).
struct TriangleHit {
  float t = 0, u = 0, v = 0;
  float err = 0;
};

namespace watertight_detail {

// The ray's constants applied to a triangle: corners relative to the origin, the shear's
// products and the sheared corners (the same float operations wherever they are needed).
struct Sheared {
  float A[3], B[3], C[3];
  float sa, ta, sb, tb, sc, tc;  // sx and sy times each corner's kz coordinate
  float ax, ay, bx, by, cx, cy;

  Sheared(const WatertightRay& r, const TriangleVertices& tri)
      : A{tri.a.x - r.org.x, tri.a.y - r.org.y, tri.a.z - r.org.z},
        B{tri.b.x - r.org.x, tri.b.y - r.org.y, tri.b.z - r.org.z},
        C{tri.c.x - r.org.x, tri.c.y - r.org.y, tri.c.z - r.org.z} {
    // Plain arrays so that the per-ray axis permutation is an indexed load, not a branch.
    sa = r.sx * A[r.kz], ta = r.sy * A[r.kz];
    sb = r.sx * B[r.kz], tb = r.sy * B[r.kz];
    sc = r.sx * C[r.kz], tc = r.sy * C[r.kz];
    ax = A[r.kx] - sa, ay = A[r.ky] - ta;
    bx = B[r.kx] - sb, by = B[r.ky] - tb;
    cx = C[r.kx] - sc, cy = C[r.ky] - tc;
  }
};

/// Whether t (with error bound err) lies in [tmin, tmax], as exact arithmetic decides it: a t
/// within err of tmin, or of tmax when it is the segment's end, is recomputed in double and
/// the comparison made on that (rounding it to float first could land on the end itself);
/// t and err are then replaced by the double's, rounded to float. With tmax_is_segment_end
/// false, tmax is a closest hit so far and t - err <= tmax suffices. The refinement is out of
/// line: it is rare.
[[gnu::noinline]] inline bool decide_refined(const WatertightRay& r, const TriangleVertices& tri, float tmin,
                                             float tmax, bool tmax_is_segment_end, float& t, float& err) {
  const RefinedT refined = watertight_t_double(r, tri, err);
  if (!(refined.err < double(err))) return t >= tmin && (tmax_is_segment_end ? t <= tmax : t - err <= tmax);
  // The float t keeps the double's side of tmin and tmax, as they are floats. Rounding adds at
  // most half an ulp (2^-24 relative); the double bound is rounded to float upwards by 2.
  const bool inside =
      refined.t >= tmin && (tmax_is_segment_end ? refined.t <= tmax : refined.t - refined.err <= tmax);
  t = static_cast<float>(refined.t);
  err = static_cast<float>(2 * refined.err) + std::abs(t) * 0x1p-24f;
  return inside;
}
inline bool decide(const WatertightRay& r, const TriangleVertices& tri, float tmin, float tmax,
                   bool tmax_is_segment_end, float& t, float& err) {
  if (std::abs(t - tmin) > err && (!tmax_is_segment_end || std::abs(t - tmax) > err))
    return t >= tmin && (tmax_is_segment_end ? t <= tmax : t - err <= tmax);
  return decide_refined(r, tri, tmin, tmax, tmax_is_segment_end, t, err);
}

// t, its error bound and the decision on [tmin, tmax] for a ray inside the triangle (edge
// functions u, v, w of one sign, det = u + v + w != 0). Out of line: it runs for the few
// triangles a ray is inside of, and the edge tests before it stay a small loop body.
[[gnu::noinline]] inline bool finish_hit(const WatertightRay& r, const TriangleVertices& tri, float u, float v,
                                         float w, float tmin, float tmax, TriangleHit& hit, bool tmax_is_segment_end) {
  const Sheared s(r, tri);
  const float det = u + v + w;
  const float az = r.sz * s.A[r.kz], bz = r.sz * s.B[r.kz], cz = r.sz * s.C[r.kz];
  const float t_scaled = u * az + v * bz + w * cz;
  const float inv_det = 1.0f / det;
  float t = t_scaled * inv_det;
  float err = watertight_t_error(
      std::abs(s.A[r.kx]) + std::abs(s.sa), std::abs(s.B[r.kx]) + std::abs(s.sb), std::abs(s.C[r.kx]) + std::abs(s.sc),
      std::abs(s.A[r.ky]) + std::abs(s.ta), std::abs(s.B[r.ky]) + std::abs(s.tb), std::abs(s.C[r.ky]) + std::abs(s.tc),
      s.ax, s.bx, s.cx, s.ay, s.by, s.cy, az, bz, cz, u, v, w, t, inv_det, 0x1p-24f, [](float x) { return std::abs(x); },
      [](float x, float y) { return std::max(x, y); });
  const bool inside = decide(r, tri, tmin, tmax, tmax_is_segment_end, t, err);
  if (!inside) return false;
  hit.t = t;
  hit.err = err;
  hit.u = v * inv_det;
  hit.v = w * inv_det;
  return true;
}

}  // namespace watertight_detail

/// True (and `hit` filled) when the ray hits the triangle at t in [tmin, tmax].
///
/// A float t within its rounding error of tmin (or of tmax, with `tmax_is_segment_end`) is
/// recomputed in double, so that a hit next to a segment end is decided as exact arithmetic
/// decides it (a shadow ray's blocker just past its start offset). With `tmax_is_segment_end`
/// false, tmax is a closest hit so far: the test then also accepts hits that may lie at or
/// before it within their error (t - err <= tmax), and the caller orders the near ties
/// (kd_detail::ClosestHitState::offer).
inline bool intersect_watertight(const WatertightRay& r, const TriangleVertices& tri, float tmin, float tmax,
                                 TriangleHit& hit, bool tmax_is_segment_end = true) {
  const watertight_detail::Sheared s(r, tri);
  float u = s.cx * s.by - s.cy * s.bx;
  float v = s.ax * s.cy - s.ay * s.cx;
  float w = s.bx * s.ay - s.by * s.ax;
  // Exactly zero edge functions are recomputed in double, which decides the edge consistently
  // for both triangles sharing it.
  if (u == 0.0f || v == 0.0f || w == 0.0f) {
    u = static_cast<float>(double(s.cx) * s.by - double(s.cy) * s.bx);
    v = static_cast<float>(double(s.ax) * s.cy - double(s.ay) * s.cx);
    w = static_cast<float>(double(s.bx) * s.ay - double(s.by) * s.ax);
  }
  if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) return false;
  if (u + v + w == 0.0f) return false;
  return watertight_detail::finish_hit(r, tri, u, v, w, tmin, tmax, hit, tmax_is_segment_end);
}

/// Whether `tri` blocks the shadow segment `ray` on [ray.tmin, ray.tmax] (`r` built from `ray`):
/// the any-hit test of every traversal (kd_detail::any_hit_triangle) and of the shadow cache
/// (render/shadow_cache.h), so a cached occluder answers exactly as a full traversal would.
inline bool blocks_segment(const WatertightRay& r, const Ray& ray, const TriangleVertices& tri) {
  TriangleHit h;
  return intersect_watertight(r, tri, ray.tmin, ray.tmax, h);
}

}  // namespace lvbrt
