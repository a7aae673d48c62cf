#include "lvbrt/visibility/shadow_shaft.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lvbrt/geometry/ray_offset.h"

namespace lvbrt {
namespace {

double abs_max(const Vec3d& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }
double norm1(const Vec3d& v) { return std::abs(v.x) + std::abs(v.y) + std::abs(v.z); }
Vec3d to_d(const Vec3f& v) { return Vec3d(v); }

// Rounding margins, as multiples of the coordinate magnitudes involved (docs/lvb.md,
// "Per-triangle visibility classes"). The float watertight test decides each edge exactly for
// corners moved by a few ulps of their distance to the ray origin, so a triangle more than
// kEdgeMargin times those magnitudes away from every ray is never reported; its segment ends
// are decided in double, so a plane that no ray crosses needs only kPlaneMargin.
constexpr double kEdgeMargin = 0x1p-18;
constexpr double kNormalAxisMargin = 0x1p-21;
constexpr double kPlaneMargin = 0x1p-36;

struct Candidate {
  std::array<Vec3d, 3> v;
  double scale;  // the magnitudes the candidate's rounding scales with
};

Candidate candidate(const ShadowShaft& w, const TriangleVertices& s) {
  Candidate c{{to_d(s.a), to_d(s.b), to_d(s.c)}, 0};
  double reach = 0;
  for (const Vec3d& p : c.v)
    for (const Vec3d& q : w.corner) reach = std::max(reach, abs_max(p - q));
  c.scale = std::max({abs_max(c.v[0]), abs_max(c.v[1]), abs_max(c.v[2])}) + w.origin_scale + reach;
  return c;
}

// support_both's arithmetic on axes given by components of type T: double for one axis,
// V4 for four axes in SIMD lanes (the separating-axis test's nine-axis groups).
using V4 = double __attribute__((vector_size(32)));
using M4 = std::int64_t __attribute__((vector_size(32)));  // lanes are 0 or -1

template <class T>
T lane_max(T a, T b) { return a > b ? a : b; }
template <class T>
T lane_min(T a, T b) { return a < b ? a : b; }
template <class T>
T lane_abs(T a) { return a < 0 ? -a : a; }

template <class T>
struct Axes {
  T x, y, z;
  T dot(const Vec3d& v) const { return x * v.x + y * v.y + z * v.z; }
};

template <class T>
std::pair<T, T> support_pair(const ShadowShaft& w, const Axes<T>& m) {
  const T ml = m.dot(w.light), mn = m.dot(w.normal), n1 = lane_abs(m.x) + lane_abs(m.y) + lane_abs(m.z);
  const T p0 = m.dot(w.corner[0]), p1 = m.dot(w.corner[1]), p2 = m.dot(w.corner[2]);
  const T hi = lane_max(lane_max(p0, p1), p2), lo = lane_min(lane_min(p0, p1), p2);
  const T origin_up = hi + (mn >= 0 ? w.eps_hi * mn : w.eps_lo * mn) + w.rho_origin * n1;     // origin_support(m)
  const T origin_down = -lo + (mn <= 0 ? -w.eps_hi * mn : -w.eps_lo * mn) + w.rho_origin * n1;  // origin_support(-m)
  const auto start = [&](T own, T opposite, T toward_light) {
    const T toward = toward_light + opposite;
    const T md = toward * (toward >= 0 ? T{} + w.inv_light_near : T{} + w.inv_light_reach);
    return own + (md >= 0 ? w.eps_hi * md : w.eps_lo * md);
  };
  const T up = lane_max(ml + w.rho_light * n1, start(origin_up, origin_down, ml));
  const T down = lane_max(-ml + w.rho_light * n1, start(origin_down, origin_up, -ml));
  return {up, down};
}

// The candidate lies beyond the shaft along m (either way) by more than `margin`·|m|, per lane.
template <class T>
auto separated_lanes(const ShadowShaft& w, const Candidate& c, const Axes<T>& m, double margin) {
  const T p0 = m.dot(c.v[0]), p1 = m.dot(c.v[1]), p2 = m.dot(c.v[2]);
  const T lo = lane_min(lane_min(p0, p1), p2), hi = lane_max(lane_max(p0, p1), p2);
  const auto [up, down] = support_pair(w, m);
  // The gap beyond either side must exceed margin·|m|: compared squared, without a root.
  const T beyond = lane_max(lo - up, -down - hi);
  const T len2 = m.x * m.x + m.y * m.y + m.z * m.z;
  return (beyond > 0) & (beyond * beyond > margin * margin * len2) & (len2 > 0);
}

bool separated_along(const ShadowShaft& w, const Candidate& c, const Vec3d& m, double margin) {
  return separated_lanes(w, c, Axes<double>{m.x, m.y, m.z}, margin);
}

// separated_along for the nine axes cross(a[i], e[j]), four lanes at a time.
bool separated_along_any(const ShadowShaft& w, const Candidate& c, const std::array<Vec3d, 3>& a,
                         const Vec3d (&e)[3], double margin) {
  // Lane k of batch b is axis 4b + k of the nine (i = axis / 3, j = axis % 3); lanes past the
  // ninth repeat the last axis.
  for (int b = 0; b < 3; ++b) {
    Vec3d mk[4];
    for (int k = 0; k < 4; ++k) {
      const int axis = std::min(4 * b + k, 8);
      mk[k] = cross(a[axis / 3], e[axis % 3]);
    }
    const Axes<V4> m{V4{mk[0].x, mk[1].x, mk[2].x, mk[3].x}, V4{mk[0].y, mk[1].y, mk[2].y, mk[3].y},
                     V4{mk[0].z, mk[1].z, mk[2].z, mk[3].z}};
    const M4 separated = separated_lanes(w, c, m, margin);
    for (int k = 0; k < 4; ++k)
      if (separated[k]) return true;
  }
  return false;
}

}  // namespace

double ShadowShaft::origin_support(const Vec3d& m) const {
  const double mn = dot(m, normal);
  const double base = std::max({dot(m, corner[0]), dot(m, corner[1]), dot(m, corner[2])});
  return base + (mn >= 0 ? eps_hi * mn : eps_lo * mn) + rho_origin * norm1(m);
}

double ShadowShaft::start_support(const Vec3d& m) const {
  // A ray's first point is o + eps d, d the unit direction from o to the light. Over o in O,
  // m.d <= max m.(L - o) / |L - o|, with |L - o| between light_near and light_reach.
  const double toward = dot(m, light) + origin_support(-m);
  const double md = toward * (toward >= 0 ? inv_light_near : inv_light_reach);
  return origin_support(m) + (md >= 0 ? eps_hi * md : eps_lo * md);
}

double ShadowShaft::support(const Vec3d& m) const {
  return std::max(dot(m, light) + rho_light * norm1(m), start_support(m));
}

std::pair<double, double> ShadowShaft::support_both(const Vec3d& m) const {
  // support(m) and support(-m) from one set of dot products (the separating-axis loop's cost).
  return support_pair(*this, Axes<double>{m.x, m.y, m.z});
}

Aabbd ShadowShaft::bounds() const {
  Aabbd out;
  for (int axis = 0; axis < 3; ++axis) {
    Vec3d e{};
    e[axis] = 1;
    const auto [up, down] = support_both(e);
    out.lo[axis] = -down;
    out.hi[axis] = up;
  }
  return out;
}

namespace {

// The part's own quantities, on the triangle's (w's light, normal, offsets and margins).
std::optional<ShadowShaft> finish_shaft(ShadowShaft w, const std::array<Vec3d, 3>& corners) {
  const Vec3d& l = w.light;
  const double theta = w.theta;
  w.corner = corners;
  double reach = 0;
  for (const Vec3d& q : corners) reach = std::max(reach, length(l - q));
  w.light_reach = reach + w.eps_hi + 2 * w.rho_origin;
  // The rounded direction normalize(L - o) strays from the segment by < 2^-21 of its length.
  w.rho_light = 0x1p-20 * w.light_reach;
  double near = std::numeric_limits<double>::infinity();
  for (const Vec3d& q : corners) near = std::min(near, dot(w.normal, l - q));
  w.light_near = near - w.eps_hi - 2 * w.rho_origin;
  // Rounded so that m.d is never underestimated: up for the positive side (over light_near),
  // down for the negative one (over light_reach).
  w.inv_light_near = (1 / w.light_near) * (1 + 0x1p-50);
  w.inv_light_reach = (1 / w.light_reach) * (1 - 0x1p-50);

  // The light must be on the normal's side by more than any of this rounding, or the
  // renderer's own front/back decision (and the offset's side) could differ from ours.
  const double margin = 4 * (theta * w.light_reach + w.rho_origin + w.eps_hi + w.rho_light);
  for (const Vec3d& q : corners)
    if (!(dot(w.normal, l - q) > margin)) return std::nullopt;
  if (!(w.light_near > 0)) return std::nullopt;
  // What kd-tree pruning asks of every node: the shaft's box, the back of its base and its
  // sides through the light (outward unit normals) with their support values.
  w.box = w.bounds();
  w.prune_axis[0] = -w.normal;
  for (int i = 0; i < 3; ++i) {
    const Vec3d& q0 = corners[i];
    Vec3d m = normalize(cross(corners[(i + 1) % 3] - q0, l - q0));
    if (dot(m, corners[(i + 2) % 3] - q0) > 0) m = -m;
    w.prune_axis[i + 1] = m;
  }
  for (std::size_t i = 0; i < w.prune_axis.size(); ++i) {
    const auto [up, down] = w.support_both(w.prune_axis[i]);
    w.prune_support[i] = up;
    w.prune_low[i] = -down;
  }
  const Vec3d centroid = (corners[0] + corners[1] + corners[2]) * (1.0 / 3);
  for (int i = 0; i < 7; ++i) {
    const Vec3d base = i < 3 ? corners[i] : i < 6 ? (corners[i - 3] + corners[(i - 2) % 3]) * 0.5 : centroid;
    const Vec3d o = base + w.normal * w.eps_hi;
    w.probe[i] = o + normalize(l - o) * w.eps_hi;
  }
  return w;
}

}  // namespace

std::optional<ShadowShaft> make_shadow_shaft(const TriangleVertices& tri, const std::array<Vec3d, 3>& corners,
                                             const Vec3f& light) {
  const Vec3d a = to_d(tri.a), b = to_d(tri.b), c = to_d(tri.c), l = to_d(light);
  const Vec3d e1 = b - a, e2 = c - a;
  const Vec3d n_raw = cross(e1, e2);
  const double n_len = length(n_raw);
  if (!(n_len > 0)) return std::nullopt;
  // Angle between the renderer's float normal normalize(cross(b - a, c - a)) and the exact one:
  // the float differences and products err by 2^-24 relative, the normalization by ~2^-22.
  const Vec3d products{std::abs(e1.y * e2.z) + std::abs(e1.z * e2.y), std::abs(e1.z * e2.x) + std::abs(e1.x * e2.z),
                       std::abs(e1.x * e2.y) + std::abs(e1.y * e2.x)};
  const double theta = 8 * 0x1p-24 * length(products) / n_len + 0x1p-21;
  if (theta > 1e-3) return std::nullopt;

  ShadowShaft w;
  w.theta = theta;
  w.normal = n_raw / n_len;
  if (dot(w.normal, l - a) < 0) w.normal = -w.normal;
  w.light = l;
  const double scale = std::max({abs_max(a), abs_max(b), abs_max(c)});
  // epsilon = kRayEpsilon x max(|hit point|, |corners|); the hit point exceeds the corners'
  // magnitude by rounding only. Along the rounded normal its normal part shrinks by <= theta.
  const double eps = double(kRayEpsilon) * scale;
  w.eps_hi = eps * (1 + 0x1p-18);
  w.eps_lo = eps * (1 - theta);
  // The hit point: barycentric interpolation in float (with w = 1 - u - v rounded), the
  // offset's addition, and the offset's part along the plane.
  // The first point o + tmin dir also carries the rounded direction's error.
  w.rho_origin = (0x1p-19 + 0x1p-23) * scale + w.eps_hi * (theta + 0x1p-20);
  w.origin_scale = scale * (1 + 0x1p-10);
  return finish_shaft(w, corners);
}

std::optional<ShadowShaft> sub_shaft(const ShadowShaft& parent, const std::array<Vec3d, 3>& corners) {
  return finish_shaft(parent, corners);
}

namespace {

// The cheap tests first, along the axes whose shaft support was computed once: the shaft's
// box and its precomputed sides, with the margin of the largest scale a candidate can have
// (its coordinates, the origin's, and their distance, which is at most their sum).
bool quickly_separated(const ShadowShaft& w, const TriangleVertices& s) {
  const Vec3d a = to_d(s.a), b = to_d(s.b), c = to_d(s.c);
  const double scale = 2 * (std::max({abs_max(a), abs_max(b), abs_max(c)}) + w.origin_scale);
  const double margin = kEdgeMargin * scale;
  for (int axis = 0; axis < 3; ++axis) {
    const double lo = std::min({a[axis], b[axis], c[axis]}), hi = std::max({a[axis], b[axis], c[axis]});
    if (lo > w.box.hi[axis] + margin || hi < w.box.lo[axis] - margin) return true;
  }
  for (std::size_t i = 0; i < w.prune_axis.size(); ++i) {
    const Vec3d& m = w.prune_axis[i];
    const double pa = dot(m, a), pb = dot(m, b), pc = dot(m, c);
    if (std::min({pa, pb, pc}) > w.prune_support[i] + margin || std::max({pa, pb, pc}) < w.prune_low[i] - margin)
      return true;
  }
  return false;
}

// Where the segments from the probes (shadow_shaft.h) to the light cross a candidate: the
// candidate's plane and, through the light, the planes of its edges oriented inward.
struct ProbeCrossing {
  std::array<Vec3d, 3> v;
  Vec3d n;
  double light_side;
  std::array<Vec3d, 3> edge_plane{};  // through the light and edge i, positive toward the triangle
  bool edges_usable = true;

  ProbeCrossing(const ShadowShaft& w, const TriangleVertices& s)
      : v{to_d(s.a), to_d(s.b), to_d(s.c)}, n(cross(v[1] - v[0], v[2] - v[0])), light_side(dot(n, w.light - v[0])) {}

  bool plane_usable() const { return light_side != 0; }
  // p strictly on the other side of the candidate's plane than the light.
  bool beyond_plane(const Vec3d& p) const {
    const double side = dot(n, p - v[0]);
    return side != 0 && (side > 0) != (light_side > 0);
  }
  // The planes through the light and each edge; computed only for candidates that need them.
  void find_edges(const ShadowShaft& w) {
    for (int i = 0; i < 3; ++i) {
      Vec3d m = cross(v[(i + 1) % 3] - v[i], w.light - v[i]);
      const double opposite = dot(m, v[(i + 2) % 3] - v[i]);
      if (opposite < 0) m = -m;
      edges_usable = edges_usable && opposite != 0;
      edge_plane[i] = m;
    }
  }
  // For p beyond the plane: 1 if the segment from p to the light crosses the triangle strictly
  // inside its edges, -1 if outside the closed triangle, 0 within rounding of an edge.
  // Rounding here is ~2^-50 of the magnitudes; the predicates' margins are 2^-18, so only a
  // candidate within far less than their margin of the probe's segment could be misjudged.
  int inside_edges(const Vec3d& p) const {
    int result = 1;
    for (int i = 0; i < 3; ++i) {
      const double inside = dot(edge_plane[i], p - v[i]);
      if (inside < 0) return -1;
      if (inside == 0) result = 0;
    }
    return result;
  }
};

}  // namespace

bool shaft_misses(const ShadowShaft& w, const TriangleVertices& s) {
  if (quickly_separated(w, s)) return true;
  // A candidate that a probe's segment (inside the shaft) crosses cannot be separated from it
  // by any axis below, margins or not: skip them. Most candidates that reach this point are such.
  ProbeCrossing probes(w, s);
  if (probes.plane_usable()) {
    bool edges = false;
    for (const Vec3d& p : w.probe) {
      if (!probes.beyond_plane(p)) continue;
      if (!edges) probes.find_edges(w), edges = true;
      if (probes.edges_usable && probes.inside_edges(p) > 0) return false;
    }
  }
  const Candidate c = candidate(w, s);
  const Vec3d e[3] = {c.v[1] - c.v[0], c.v[2] - c.v[1], c.v[0] - c.v[2]};
  const double margin = kEdgeMargin * c.scale;
  // The separating axis theorem's full set for the unwidened shaft, the axes that separate
  // most candidates first (counted on kitchen_paper): the candidate's edges against the
  // shaft's edges toward the light,
  const std::array<Vec3d, 3> lateral{w.light - w.corner[0], w.light - w.corner[1], w.light - w.corner[2]};
  if (separated_along_any(w, c, lateral, e, margin)) return true;
  // the candidate's plane (no ray crosses it, so the exact segment-end decisions settle it),
  if (separated_along(w, c, cross(e[0], c.v[2] - c.v[0]), kPlaneMargin * c.scale)) return true;
  // the lit triangle's own plane (coplanar and convex neighbours behind it),
  if (separated_along(w, c, w.normal, kNormalAxisMargin * c.scale)) return true;
  // the shaft's sides through the light and an edge of the (sub-)triangle,
  for (int i = 0; i < 3; ++i) {
    const Vec3d& q0 = w.corner[i];
    const Vec3d& q1 = w.corner[(i + 1) % 3];
    if (separated_along(w, c, cross(q1 - q0, w.light - q0), margin)) return true;
  }
  // and the candidate's edges against the (sub-)triangle's.
  const std::array<Vec3d, 3> sides{w.corner[1] - w.corner[0], w.corner[2] - w.corner[1], w.corner[0] - w.corner[2]};
  if (separated_along_any(w, c, sides, e, margin)) return true;
  return false;
}

bool shaft_blocked_by(const ShadowShaft& w, const TriangleVertices& s) {
  // A blocker stops every ray strictly inside, those of the probes too: a cheap necessary test.
  {
    ProbeCrossing probes(w, s);
    if (!probes.plane_usable()) return false;
    for (const Vec3d& p : w.probe)
      if (!probes.beyond_plane(p)) return false;
    probes.find_edges(w);
    if (!probes.edges_usable) return false;
    for (const Vec3d& p : w.probe)
      if (probes.inside_edges(p) < 0) return false;
  }
  const Candidate c = candidate(w, s);
  const Vec3d raw = cross(c.v[1] - c.v[0], c.v[2] - c.v[0]);
  const double len = length(raw);
  if (!(len > 0)) return false;
  Vec3d ns = raw / len;
  const double margin = kEdgeMargin * c.scale;
  // The light strictly on one side, every origin strictly on the other, each by more than the
  // ray's first epsilon (tmin) and its last 1e-5 (tmax) plus the rounding margin.
  double light_side = dot(ns, w.light - c.v[0]);
  if (light_side < 0) {
    ns = -ns;
    light_side = -light_side;
  }
  const double light_gap = light_side - w.rho_light * norm1(ns) - 2e-5 * w.light_reach - margin;
  const double origin_gap = dot(ns, c.v[0]) - w.origin_support(ns) - 2 * w.eps_hi - margin;
  if (!(light_gap > 0) || !(origin_gap > 0)) return false;
  // Every crossing point inside the candidate by more than the margin. A crossing point is
  // X = L + lambda (o - L), lambda = d_L / (d_L + d_o) with d the distances to the plane, so
  // its distance inside a plane through the light and an edge is lambda times the origin's.
  // The rounded ray strays from the segment by rho_light, which the crossing point turns into
  // rho_light / sin of the ray's angle to the plane.
  const double origin_far = dot(ns, c.v[0]) + w.origin_support(-ns);
  const double lambda_min = light_gap / (light_side + w.rho_light * norm1(ns) + origin_far);
  const double sin_min = (light_gap + origin_gap) / w.light_reach;
  const double lateral = 2 * w.rho_light / std::min(1.0, sin_min);
  for (int i = 0; i < 3; ++i) {
    const Vec3d& s0 = c.v[i];
    const Vec3d& s1 = c.v[(i + 1) % 3];
    const Vec3d& s2 = c.v[(i + 2) % 3];
    Vec3d m = cross(s1 - s0, w.light - s0);
    const double mlen = length(m);
    if (!(mlen > 0)) return false;
    m = m / mlen;
    if (dot(m, s2 - s0) < 0) m = -m;
    // Smallest distance of an origin to the plane, on the inside.
    const double inside = -w.origin_support(-m) - dot(m, s0);
    if (!(inside * lambda_min > margin + lateral)) return false;
  }
  return true;
}

bool shaft_excludes_box(const ShadowShaft& w, const Aabbf& box) {
  const Vec3d lo = to_d(box.lo), hi = to_d(box.hi);
  const double margin = kEdgeMargin * (std::max(abs_max(lo), abs_max(hi)) + w.origin_scale) * 4;
  // The shaft's box first, then the precomputed side planes (unit normals).
  for (int axis = 0; axis < 3; ++axis)
    if (lo[axis] > w.box.hi[axis] + margin || hi[axis] < w.box.lo[axis] - margin) return true;
  for (std::size_t i = 0; i < w.prune_axis.size(); ++i) {
    const Vec3d& m = w.prune_axis[i];
    const double box_min = (m.x >= 0 ? m.x * lo.x : m.x * hi.x) + (m.y >= 0 ? m.y * lo.y : m.y * hi.y) +
                           (m.z >= 0 ? m.z * lo.z : m.z * hi.z);
    const double box_max = (m.x >= 0 ? m.x * hi.x : m.x * lo.x) + (m.y >= 0 ? m.y * hi.y : m.y * lo.y) +
                           (m.z >= 0 ? m.z * hi.z : m.z * lo.z);
    if (box_min > w.prune_support[i] + margin || box_max < w.prune_low[i] - margin) return true;
  }
  return false;
}

}  // namespace lvbrt
