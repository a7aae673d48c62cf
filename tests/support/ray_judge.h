#pragma once
// Judging an engine's answer to one ray query against the exact reference (exact_ray.h).
// Engines decide edges in float: a ray passing within rounding of a triangle's edge may be
// given to either side of it. Such answers are told apart from wrong ones, so that tests can
// demand "exact or beside an edge" of our kd-tree and count how often Embree is wrong.

#include <cstdint>
#include <span>
#include <string>

#include "lvbrt/accel/kdtree.h"
#include "support/exact_ray.h"

namespace lvbrt::testing {

/// How far (barycentric) from `tri`'s edges float rounding may move the point where the ray
/// crosses it: the corners relative to the origin carry errors of about 2^-24 of their distance
/// from it, and the triangle's width seen along the ray (twice its projected area over its
/// longest edge) turns that into barycentrics; 64 times that leaves room for the shear and the
/// edge functions' own rounding. Derived here, independently of the engines' code.
double edge_rounding(const Ray& ray, const TriangleVertices& tri);

enum class Verdict : std::uint8_t {
  kExact,       ///< the exact answer (closest hits: an exactly closest triangle, t within tolerance)
  kBesideEdge,  ///< differs from it only by edges the exact ray passes within edge_rounding() of
  kWrong,
};
const char* to_string(Verdict v);

struct Judgement {
  Verdict verdict = Verdict::kExact;
  std::string detail;  ///< what differs, for kBesideEdge and kWrong
};

/// A closest-hit answer (triangle, t). t must lie within `t_tolerance` of the exact t, or
/// within the watertight test's own error bound for that triangle when t_tolerance < 0.
Judgement judge_closest(std::span<const TriangleVertices> tris, const Ray& ray, const RayHit& got,
                        double t_tolerance = -1);

/// An any-hit answer on [ray.tmin, ray.tmax]. The segment's ends are decided exactly: no
/// allowance is made for a blocker just inside or outside them. Closest hits are ordered
/// exactly too: a hit behind another that no rounding of edges explains is wrong, however
/// close their t.
Judgement judge_occluded(std::span<const TriangleVertices> tris, const Ray& ray, bool blocked);

/// Verdict counts over many queries.
struct VerdictTally {
  std::uint64_t exact = 0, beside_edge = 0, wrong = 0;
  void add(Verdict v) { ++(v == Verdict::kExact ? exact : v == Verdict::kBesideEdge ? beside_edge : wrong); }
  std::uint64_t total() const { return exact + beside_edge + wrong; }
};

}  // namespace lvbrt::testing
