#pragma once
// The region every shadow ray from a (part of a) triangle toward a point light can reach, and
// the two conservative predicates the visibility classes are built from: "this triangle can
// block none of these rays" and "this triangle blocks every one of them". docs/lvb.md
// ("Per-triangle visibility classes") gives the argument; in short, the region covers the
// renderer's real rays (hit point rounding, the origin offset along a rounded normal, the
// rounded direction), and each predicate answers yes only with a margin that the float
// ray-triangle test's rounding cannot cross, so a yes is never wrong; a no only costs a ray.

#include <array>
#include <optional>
#include <utility>

#include "lvbrt/geometry/aabb.h"
#include "lvbrt/geometry/triangle.h"
#include "lvbrt/geometry/vec.h"

namespace lvbrt {

/// O = conv(q0, q1, q2) ⊕ {e·n : e in [eps_lo, eps_hi]} ⊕ Box(rho_origin) holds the origins o
/// of the shadow rays of hits on the part q0 q1 q2 of a triangle; each ray starts at
/// o + eps·dir (tmin = eps) and ends short of the light. The shaft is the convex hull of those
/// first points and L ⊕ Box(rho_light), evaluated through its support function.
struct ShadowShaft {
  Vec3d light;
  double rho_light = 0;
  std::array<Vec3d, 3> corner;  ///< the (sub-)triangle, exactly on the parent's plane
  Vec3d normal;                 ///< unit, on the light's side
  double theta = 0;             ///< bound on the angle between the renderer's float normal and `normal`
  double eps_lo = 0, eps_hi = 0;
  double rho_origin = 0;
  double origin_scale = 0;  ///< largest coordinate magnitude of an origin (for rounding margins)
  double light_reach = 0;   ///< largest distance from an origin to the light
  double light_near = 0;    ///< smallest distance from an origin to the light (> 0)
  double inv_light_near = 0, inv_light_reach = 0;
  Aabbd box;                               ///< bounds()
  std::array<Vec3d, 4> prune_axis{};       ///< -normal and the three sides' outward normals
  std::array<double, 4> prune_support{};   ///< support() along each
  std::array<double, 4> prune_low{};       ///< -support(-axis): the shaft's low end along each
  /// First points of seven of the rays (from the corners, the edge midpoints and the centroid,
  /// offset by eps_hi): each segment from one to the light lies in the shaft.
  std::array<Vec3d, 7> probe{};

  /// max over the shaft of m·x (m need not be unit).
  double support(const Vec3d& m) const;
  /// {support(m), support(-m)}, computed together.
  std::pair<double, double> support_both(const Vec3d& m) const;
  /// max over the origins O of m·x.
  double origin_support(const Vec3d& m) const;
  /// max over the rays' first points of m·x.
  double start_support(const Vec3d& m) const;
  /// The shaft's bounding box.
  Aabbd bounds() const;
};

/// The shaft of the part `corners` (barycentric sub-triangle of `tri`, in world space) toward
/// the light at `light` (the float position the renderer uses), or nothing when no safe
/// answer is possible: the light within rounding of the triangle's plane, or a triangle so
/// thin that its rounded normal (the offset's direction) is unreliable.
std::optional<ShadowShaft> make_shadow_shaft(const TriangleVertices& tri, const std::array<Vec3d, 3>& corners,
                                             const Vec3f& light);

/// The shaft of a part of `parent`'s part (corners on the same triangle, as its children
/// are): make_shadow_shaft's result without recomputing what depends on the triangle only.
std::optional<ShadowShaft> sub_shaft(const ShadowShaft& parent, const std::array<Vec3d, 3>& corners);

/// True only if no shadow ray of the shaft can hit `s` (the float watertight test included).
bool shaft_misses(const ShadowShaft& w, const TriangleVertices& s);

/// True only if every shadow ray of the shaft hits `s` strictly inside, between its ends.
bool shaft_blocked_by(const ShadowShaft& w, const TriangleVertices& s);

/// Whether the box lies outside the shaft by more than the candidate margin (kd-tree pruning:
/// a triangle that any ray could hit has a point in some leaf cell this keeps).
bool shaft_excludes_box(const ShadowShaft& w, const Aabbf& box);

}  // namespace lvbrt
