#pragma once
// Clipping a triangle to an axis-aligned box, for perfect splits and for tests of the
// tree invariants.

#include <array>
#include <cstddef>

#include "lvbrt/geometry/aabb.h"
#include "lvbrt/geometry/triangle.h"

namespace lvbrt {

/// The polygon triangle ∩ box (closed box), computed in double; returns its vertex count
/// (0 when they do not meet; a polygon touching the box only at its boundary may be a
/// segment or point, listed with repeated vertices).
std::size_t clip_triangle(const TriangleVertices& tri, const Aabbd& box, std::array<Vec3d, 9>& out);

/// Bounds of triangle ∩ box, rounded outwards to float and kept inside `box` (empty when
/// they do not meet).
Aabbf clipped_bounds(const TriangleVertices& tri, const Aabbf& box);

}  // namespace lvbrt
