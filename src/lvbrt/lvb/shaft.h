#pragma once
// The region between a point light and a leaf box (lvb-method.md §2): the union of 0-3
// pyramids ("frustums") with apex at the light and a face of the box that faces the light as
// base. Every test errs towards "may block" (§5.3): both boxes are widened by a margin and a
// box counts as outside a plane only when it is clearly outside.

#include <array>
#include <cstdint>

#include "lvbrt/geometry/aabb.h"
#include "lvbrt/geometry/vec.h"

namespace lvbrt {

/// A plane n·x + d = 0 with n pointing out of the frustum.
struct Plane {
  Vec3d n;
  double d = 0;
};

/// Apex at the light, base a box face: four side planes plus the base plane.
struct Frustum {
  std::array<Plane, 5> planes;
  std::array<Vec3d, 4> base;  ///< the base face's corners (the fifth vertex is the light)
};

/// Which boxes count as blockers of a shaft. Only kConservative is safe for rendering: the
/// others are readings of the paper's "a leaf included in the frustum", kept to study what
/// they cull and get wrong (docs/lvb.md, "How the paper's test must be read").
enum class BlockerTest {
  kConservative,  ///< the box may intersect a frustum (no separating plane among its five)
  kNaive,         ///< a corner of the box lies in a frustum, or a frustum's vertex in the box
  kAllCorners,    ///< all eight corners of the box lie in one frustum
  kCentre,        ///< the centre of the box lies in a frustum
};

/// For a flat leaf box (zero extent on `axis`) the shaft is one pyramid over the box itself,
/// and its base is open: nothing behind a zero-thickness box can lie on a segment from the box
/// to the light, so a box lying in or behind the base plane cannot block (lvb-method.md §5.3).
struct OpenBase {
  int axis = -1;        ///< -1: not used
  double face = 0;      ///< the plane coordinate of the flat box
  bool light_above = true;  ///< light on the + side of the plane
};

class Shaft {
 public:
  /// `box` is the leaf's box; `margin` (absolute) widens it and every tested box.
  Shaft(const Vec3d& light, const Aabbd& box, double margin);

  /// True when the light lies inside the (widened) box: no shaft, the leaf cannot be culled.
  bool light_inside() const { return frustum_count_ == 0; }
  /// 0-3: the number of box faces that face the light (Table 1).
  int frustum_count() const { return frustum_count_; }
  const Frustum& frustum(int i) const { return frustums_[i]; }

  /// The candidate filter: `box` overlaps the box spanned by the light and the leaf box
  /// (the paper's "ray bounding box") on all three axes.
  bool candidate(const Aabbd& box) const;
  /// Whether `box` (widened) may intersect the union of the frustums; conservative.
  bool may_intersect(const Aabbd& box) const;
  /// Whether `box` blocks by `test`. Each non-conservative test implies may_intersect() of
  /// the box and of every box containing it, so a walk that prunes with may_intersect() still
  /// finds every blocker the test names. Points count as inside within the margin.
  bool blocks(const Aabbd& box, BlockerTest test) const;

 private:
  bool behind_open_base(const Aabbd& box) const;
  bool point_inside(const Frustum& f, const Vec3d& p) const;

  Vec3d light_;
  int frustum_count_ = 0;
  std::array<Frustum, 3> frustums_;
  OpenBase open_base_;
  Aabbd ray_box_;
  double margin_ = 0;
};

}  // namespace lvbrt
