#include "support/exact_ray.h"

#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace lvbrt::testing {
namespace {

using Q = mpq_class;  // converting a float or double to it is exact
struct Q3 {
  Q x, y, z;
  const Q& operator[](int i) const { return i == 0 ? x : i == 1 ? y : z; }
};

Q3 q3(const Vec3f& v) { return {Q(v.x), Q(v.y), Q(v.z)}; }
Q3 operator-(const Q3& a, const Q3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Q3 operator+(const Q3& a, const Q3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Q3 operator*(const Q3& a, const Q& s) { return {a.x * s, a.y * s, a.z * s}; }
Q dot(const Q3& a, const Q3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Q3 cross(const Q3& a, const Q3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

struct Q2 {
  Q x, y;
};
Q orient(const Q2& a, const Q2& b, const Q2& c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }
bool between(const Q& a, const Q& b, const Q& x) { return std::min(a, b) <= x && x <= std::max(a, b); }
bool on_segment(const Q2& p, const Q2& q, const Q2& r) {  // r collinear with pq
  return between(p.x, q.x, r.x) && between(p.y, q.y, r.y);
}

// Segment pq (parameters 0 -> 1) against the closed triangle abc in the plane: the smallest
// parameter at which it is inside, if any.
std::optional<Q> segment_enters_triangle(const Q2& p, const Q2& q, const std::array<Q2, 3>& tri) {
  const auto inside = [&](const Q2& x) {
    const int s0 = sgn(orient(tri[0], tri[1], x)), s1 = sgn(orient(tri[1], tri[2], x)),
              s2 = sgn(orient(tri[2], tri[0], x));
    return (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0);
  };
  if (inside(p)) return Q(0);
  std::optional<Q> best;
  const auto consider = [&](const Q& lambda) {
    if (!best || lambda < *best) best = lambda;
  };
  const Q2 pq{q.x - p.x, q.y - p.y};
  const Q pq_len2 = pq.x * pq.x + pq.y * pq.y;
  for (int e = 0; e < 3; ++e) {
    const Q2& r = tri[e];
    const Q2& s = tri[(e + 1) % 3];
    const Q o1 = orient(p, q, r), o2 = orient(p, q, s);
    const Q o3 = orient(r, s, p), o4 = orient(r, s, q);
    if (sgn(o1) == 0 && sgn(o2) == 0) {  // collinear: the overlap starts at r, s or p
      const auto param = [&](const Q2& x) { return ((x.x - p.x) * pq.x + (x.y - p.y) * pq.y) / pq_len2; };
      for (const Q2* x : {&r, &s})
        if (on_segment(p, q, *x)) consider(param(*x));
      if (on_segment(r, s, p)) consider(Q(0));
      continue;
    }
    const bool crosses = sgn(o1) * sgn(o2) <= 0 && sgn(o3) * sgn(o4) <= 0;
    if (crosses) consider(o3 / (o3 - o4));
  }
  if (!best && inside(q)) best = Q(1);  // unreachable for a closed triangle, kept for safety
  return best;
}

// Finite stand-ins for infinite segment ends, beyond the triangle along the direction: a
// point past every corner's projection cannot be inside the triangle.
Q finite_end(const Q3& o, const Q3& d, const std::array<Q3, 3>& v, bool upper) {
  const Q dd = dot(d, d);
  Q extreme = dot(v[0] - o, d) / dd;
  for (int i = 1; i < 3; ++i) {
    const Q s = dot(v[i] - o, d) / dd;
    extreme = upper ? std::max(extreme, s) : std::min(extreme, s);
  }
  if (upper) return Q(extreme + 1);
  return Q(extreme - 1);
}

double to_double(const Q& q) { return q.get_d(); }

struct HitQ {
  ExactHit hit;
  Q t;  // exact; hit.t is it rounded
};

std::optional<HitQ> intersect(const Ray& ray, const TriangleVertices& tri) {
  const Q3 o = q3(ray.org), d = q3(ray.dir);
  const std::array<Q3, 3> v{q3(tri.a), q3(tri.b), q3(tri.c)};
  const Q3 e1 = v[1] - v[0], e2 = v[2] - v[0], n = cross(e1, e2);
  if (sgn(n.x) == 0 && sgn(n.y) == 0 && sgn(n.z) == 0) return std::nullopt;
  const bool lo_inf = std::isinf(ray.tmin) && ray.tmin < 0, hi_inf = std::isinf(ray.tmax) && ray.tmax > 0;
  if (std::isnan(ray.tmin) || std::isnan(ray.tmax) || ray.tmin > ray.tmax) return std::nullopt;
  const Q3 s = o - v[0];
  const Q det = -dot(d, n);
  ExactHit hit;
  {
    const double dn = std::sqrt(to_double(dot(d, d))) * std::sqrt(to_double(dot(n, n)));
    hit.cosine = std::abs(to_double(det)) / dn;
  }
  if (sgn(det) != 0) {
    const Q t = dot(s, n) / det;
    if (!lo_inf && t < Q(ray.tmin)) return std::nullopt;
    if (!hi_inf && t > Q(ray.tmax)) return std::nullopt;
    const Q3 md = d * Q(-1);
    const Q u = dot(md, cross(s, e2)) / det;
    const Q w = dot(md, cross(e1, s)) / det;
    const Q rest = Q(1) - u - w;
    if (sgn(u) < 0 || sgn(w) < 0 || sgn(rest) < 0) return std::nullopt;
    hit.t = to_double(t);
    hit.edge = std::min({to_double(u), to_double(w), to_double(rest)});
    return HitQ{hit, t};
  }
  if (sgn(dot(s, n)) != 0) return std::nullopt;  // parallel, off the plane
  // In the plane: drop the axis of the normal's largest component and test in 2D.
  const Q ax = abs(n.x), ay = abs(n.y), az = abs(n.z);
  const int k = ax >= ay && ax >= az ? 0 : (ay >= az ? 1 : 2);
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  const Q t0 = lo_inf ? finite_end(o, d, v, false) : Q(ray.tmin);
  const Q t1 = hi_inf ? finite_end(o, d, v, true) : Q(ray.tmax);
  const Q3 p0 = o + d * t0, p1 = o + d * t1;
  const std::array<Q2, 3> tri2{Q2{v[0][i], v[0][j]}, Q2{v[1][i], v[1][j]}, Q2{v[2][i], v[2][j]}};
  const std::optional<Q> lambda = segment_enters_triangle({p0[i], p0[j]}, {p1[i], p1[j]}, tri2);
  if (!lambda) return std::nullopt;
  const Q t = t0 + (t1 - t0) * *lambda;
  hit.t = to_double(t);
  hit.coplanar = true;
  hit.edge = 0;
  return HitQ{hit, t};
}

// The segment's bounding box in doubles, rounded outwards, so that skipping a triangle whose
// float box misses it never skips a hit.
Aabb<double> segment_box(const Ray& ray) {
  Aabb<double> box;
  for (int a = 0; a < 3; ++a) {
    double lo = ray.org[a], hi = ray.org[a];
    for (float t : {ray.tmin, ray.tmax}) {
      double x;
      if (std::isinf(t))
        x = ray.dir[a] == 0 ? double(ray.org[a]) : ((t > 0) == (ray.dir[a] > 0) ? INFINITY : -INFINITY);
      else
        x = Q(Q(ray.org[a]) + Q(ray.dir[a]) * Q(t)).get_d();
      lo = std::min(lo, std::nextafter(x, -INFINITY));
      hi = std::max(hi, std::nextafter(x, INFINITY));
    }
    box.lo[a] = lo;
    box.hi[a] = hi;
  }
  return box;
}

// A filter in double that only ever answers "misses" when exact arithmetic would: each
// barycentric numerator, the determinant and the t range tests are triple products of
// differences of floats, and a sign is trusted only when the value exceeds 32 units of
// roundoff of the products' absolute sum (each product has three rounded factors and two
// rounded multiplications; the sums five roundings: 10 units suffice to first order).
struct Triple {
  double value, bound;
};
Triple triple(const Vec3d& x, const Vec3d& y, const Vec3d& z) {
  const Vec3d c = cross(y, z);
  const Vec3d ax{std::abs(x.x), std::abs(x.y), std::abs(x.z)};
  const double perm = ax.x * (std::abs(y.y * z.z) + std::abs(y.z * z.y)) +
                      ax.y * (std::abs(y.z * z.x) + std::abs(y.x * z.z)) +
                      ax.z * (std::abs(y.x * z.y) + std::abs(y.y * z.x));
  return {dot(x, c), 32 * 0x1p-53 * perm};
}
bool certainly_negative(double value, double bound) { return value < -bound; }

bool certainly_misses(const Ray& ray, const TriangleVertices& tri) {
  const Vec3d o(ray.org), d(ray.dir), a(tri.a), b(tri.b), c(tri.c);
  const Vec3d md = d * -1.0, s = o - a, e1 = b - a, e2 = c - a;
  const Triple det = triple(md, e1, e2);
  if (!(std::abs(det.value) > det.bound)) return false;  // near parallel: leave it to the exact test
  const double sign = det.value > 0 ? 1 : -1;
  const Triple u = triple(md, s, e2), w = triple(md, e1, s), t = triple(s, e1, e2);
  // Each numerator over det must be >= 0 (rest = det - u - w), tmin <= t / det <= tmax.
  if (certainly_negative(sign * u.value, u.bound) || certainly_negative(sign * w.value, w.bound)) return true;
  const double rest = det.value - u.value - w.value;
  if (certainly_negative(sign * rest, 2 * (det.bound + u.bound + w.bound) + 0x1p-50 * std::abs(rest))) return true;
  const auto beyond = [&](double end, double direction) {  // direction (t/det - end) < 0 for sure
    if (std::isinf(end)) return false;
    const double diff = t.value - end * det.value;
    const double bound = 2 * (t.bound + std::abs(end) * det.bound) + 0x1p-50 * (std::abs(t.value) + std::abs(end * det.value));
    return certainly_negative(direction * sign * diff, bound);
  };
  return beyond(ray.tmin, 1) || beyond(ray.tmax, -1);
}

bool box_may_meet(const Aabb<double>& box, const TriangleVertices& tri) {
  const Aabbf b = tri.bounds();
  for (int a = 0; a < 3; ++a)
    if (double(b.hi[a]) < box.lo[a] || double(b.lo[a]) > box.hi[a]) return false;
  return true;
}

std::vector<HitQ> all_hits(const Ray& ray, std::span<const TriangleVertices> tris) {
  const Aabb<double> box = segment_box(ray);
  std::vector<HitQ> hits;
  for (std::size_t i = 0; i < tris.size(); ++i) {
    if (!box_may_meet(box, tris[i]) || certainly_misses(ray, tris[i])) continue;
    if (std::optional<HitQ> h = intersect(ray, tris[i])) {
      h->hit.triangle = static_cast<std::uint32_t>(i);
      hits.push_back(std::move(*h));
    }
  }
  return hits;
}

}  // namespace

std::optional<ExactHit> exact_intersect(const Ray& ray, const TriangleVertices& tri) {
  std::optional<HitQ> h = intersect(ray, tri);
  if (!h) return std::nullopt;
  return h->hit;
}

std::optional<ExactHit> exact_plane_hit(const Ray& ray, const TriangleVertices& tri) {
  const Q3 o = q3(ray.org), d = q3(ray.dir);
  const Q3 a = q3(tri.a), e1 = q3(tri.b) - a, e2 = q3(tri.c) - a, n = cross(e1, e2), s = o - a;
  const Q det = -dot(d, n);
  if (sgn(det) == 0) return std::nullopt;
  const Q3 md = d * Q(-1);
  const Q u = dot(md, cross(s, e2)) / det, w = dot(md, cross(e1, s)) / det;
  const Q rest = Q(1) - u - w;
  ExactHit hit;
  hit.t = to_double(Q(dot(s, n) / det));
  hit.edge = std::min({to_double(u), to_double(w), to_double(rest)});
  hit.cosine = std::abs(to_double(det)) / (std::sqrt(to_double(dot(d, d))) * std::sqrt(to_double(dot(n, n))));
  return hit;
}

std::vector<ExactHit> exact_near_hits(const Ray& ray, std::span<const TriangleVertices> tris, double slack) {
  const Aabb<double> box = segment_box(ray);
  std::vector<ExactHit> out;
  for (std::size_t i = 0; i < tris.size(); ++i) {
    // Points within `slack` of the triangle lie in its box widened by slack times its extent.
    Aabbf b = tris[i].bounds();
    bool overlaps = true;
    for (int a = 0; a < 3; ++a) {
      const double grow = slack * (double(b.hi[a]) - b.lo[a]) * 2 + 1e-30;
      overlaps = overlaps && !(double(b.hi[a]) + grow < box.lo[a] || double(b.lo[a]) - grow > box.hi[a]);
    }
    if (!overlaps) continue;
    std::optional<ExactHit> h = exact_plane_hit(ray, tris[i]);
    if (!h || h->edge < -slack || h->t < double(ray.tmin) || h->t > double(ray.tmax)) continue;
    h->triangle = static_cast<std::uint32_t>(i);
    out.push_back(*h);
  }
  return out;
}

std::vector<ExactHit> exact_all_hits(const Ray& ray, std::span<const TriangleVertices> tris) {
  std::vector<ExactHit> out;
  for (const HitQ& h : all_hits(ray, tris)) out.push_back(h.hit);
  return out;
}

ExactClosest exact_closest(const Ray& ray, std::span<const TriangleVertices> tris) {
  const std::vector<HitQ> hits = all_hits(ray, tris);
  const HitQ* best = nullptr;
  for (const HitQ& h : hits)
    if (!best || h.t < best->t) best = &h;  // index order, so ties keep the lower index
  ExactClosest out;
  if (!best) return out;
  out.hit = best->hit;
  for (const HitQ& h : hits)
    if (h.t == best->t) out.tied.push_back(h.hit.triangle);
  return out;
}

}  // namespace lvbrt::testing
