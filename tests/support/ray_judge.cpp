#include "support/ray_judge.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace lvbrt::testing {
namespace {

// Candidates for "blocked within rounding": planes met within this much (barycentric) of
// their triangle; edge_rounding() then decides per triangle.
constexpr double kNearSlack = 0.05;

std::string describe(const ExactHit& h) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "triangle %u at t %.9g (barycentric %.3g from an edge%s)", h.triangle, h.t, h.edge,
                h.coplanar ? ", in its plane" : "");
  return buf;
}

// The watertight test's error bound for the ray's line and `tri`, as the yardstick of float
// resolution there; a relative 1e-6 where the test finds no hit (beside an edge).
double float_tolerance(const Ray& ray, const TriangleVertices& tri, double t) {
  TriangleHit h;
  const float inf = std::numeric_limits<float>::infinity();
  if (intersect_watertight(WatertightRay(ray), tri, -inf, inf, h)) return double(h.err) * (1 + 1e-6);
  return 1e-6 * std::abs(t);
}

// Whether every exact hit before `t_limit` is one a float test may miss (near an edge or in
// the triangle's plane, which has edge 0).
bool only_missable_before(std::span<const TriangleVertices> tris, const Ray& ray, const std::vector<ExactHit>& hits,
                          double t_limit) {
  for (const ExactHit& h : hits)
    if (h.t < t_limit && h.edge >= edge_rounding(ray, tris[h.triangle])) return false;
  return true;
}

double largest(double a, double b, double c) { return std::max({a, b, c}); }

}  // namespace

double edge_rounding(const Ray& ray, const TriangleVertices& tri) {
  const Vec3d o(ray.org), d = normalize(Vec3d(ray.dir)), a(tri.a), b(tri.b), c(tri.c);
  const double reach = largest(length(a - o), length(b - o), length(c - o));
  const double longest = largest(length(b - a), length(c - b), length(a - c));
  const double projected = std::abs(dot(cross(b - a, c - a), d));
  if (!(projected > 0)) return std::numeric_limits<double>::infinity();
  return 64 * 0x1p-24 * reach * longest / projected;
}

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::kExact: return "exact";
    case Verdict::kBesideEdge: return "beside an edge";
    case Verdict::kWrong: return "wrong";
  }
  return "?";
}

Judgement judge_closest(std::span<const TriangleVertices> tris, const Ray& ray, const RayHit& got,
                        double t_tolerance) {
  const ExactClosest ref = exact_closest(ray, tris);
  if (!got.hit()) {
    if (!ref.found()) return {};
    const std::vector<ExactHit> hits = exact_all_hits(ray, tris);
    const bool missable = only_missable_before(tris, ray, hits, std::numeric_limits<double>::infinity());
    return {missable ? Verdict::kBesideEdge : Verdict::kWrong, "miss, exact " + describe(ref.hit)};
  }
  const TriangleVertices& g = tris[got.triangle];
  const double tol = t_tolerance >= 0 ? t_tolerance : float_tolerance(ray, g, got.t);
  char what[96];
  std::snprintf(what, sizeof what, "triangle %u at t %.9g", got.triangle, double(got.t));
  if (ref.found() && std::find(ref.tied.begin(), ref.tied.end(), got.triangle) != ref.tied.end()) {
    if (std::abs(double(got.t) - ref.hit.t) <= tol) return {};
    return {Verdict::kWrong, std::string(what) + ": t off by more than " + std::to_string(tol) + ", exact " +
                                 describe(ref.hit)};
  }
  // Another triangle, or a hit where exact arithmetic finds none: acceptable only if the ray
  // passes within rounding of that triangle, at its t, and everything exactly before that
  // may be missed by rounding.
  const std::optional<ExactHit> plane = exact_plane_hit(ray, g);
  const std::string exact = ref.found() ? ", exact " + describe(ref.hit) : ", exact miss";
  if (!plane) return {Verdict::kWrong, std::string(what) + " (parallel to it)" + exact};
  char b[96];
  std::snprintf(b, sizeof b, " (its plane at t %.9g, barycentric %.3g)", plane->t, plane->edge);
  const bool near_triangle = plane->edge >= -edge_rounding(ray, g) && std::abs(plane->t - double(got.t)) <= tol;
  const bool in_range = plane->t >= double(ray.tmin) && plane->t <= double(ray.tmax);
  if (near_triangle && in_range && only_missable_before(tris, ray, exact_all_hits(ray, tris), plane->t))
    return {Verdict::kBesideEdge, std::string(what) + b + exact};
  return {Verdict::kWrong, std::string(what) + b + exact};
}

Judgement judge_occluded(std::span<const TriangleVertices> tris, const Ray& ray, bool blocked) {
  const std::vector<ExactHit> hits = exact_all_hits(ray, tris);
  if (blocked == !hits.empty()) return {};
  if (!blocked) {
    const bool missable = only_missable_before(tris, ray, hits, std::numeric_limits<double>::infinity());
    return {missable ? Verdict::kBesideEdge : Verdict::kWrong, "clear, exact blocker " + describe(hits.front())};
  }
  // Blocked where exact arithmetic finds nothing: acceptable if some triangle's plane is met
  // inside the segment within rounding of the triangle.
  for (const ExactHit& h : exact_near_hits(ray, tris, kNearSlack)) {
    if (h.edge < -edge_rounding(ray, tris[h.triangle])) continue;
    char b[96];
    std::snprintf(b, sizeof b, "blocked, exact clear; triangle %u passes at barycentric %.3g", h.triangle, h.edge);
    return {Verdict::kBesideEdge, b};
  }
  return {Verdict::kWrong, "blocked, exact clear"};
}

}  // namespace lvbrt::testing
