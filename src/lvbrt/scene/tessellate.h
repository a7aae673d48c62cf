#pragma once
// Turns analytic primitives into triangle meshes in their local frame.

#include "lvbrt/scene/scene_description.h"

namespace lvbrt {

/// Default segments around a sphere or cone: at 1920x1080 a sphere filling the view shows
/// no visible facets with smooth normals (silhouette error below a pixel at 96 segments).
inline constexpr int kDefaultTessellation = 96;

/// Sphere with `segments` slices around the pole axis (y) and segments/2 stacks, with smooth
/// normals. A negative radius means "inside only": the normals and winding point inwards.
void append_sphere(MeshSource& mesh, const Vec3d& center, double radius, int segments);

/// Cone or cylinder without caps from base (radius base_r) to apex (radius apex_r), smooth
/// normals. Negative radii mean inside only (aff-format.md §3.5).
void append_cone(MeshSource& mesh, const Vec3d& base, double base_r, const Vec3d& apex,
                 double apex_r, int segments);

/// Axis-aligned box, 12 triangles wound counter-clockwise seen from outside, no normals.
void append_box(MeshSource& mesh, const Vec3d& lo, const Vec3d& hi);

/// Convex planar polygon as a fan (0, k, k+1); normals optional (empty or one per vertex).
void append_polygon(MeshSource& mesh, std::span<const Vec3d> vertices,
                    std::span<const Vec3d> normals = {});

}  // namespace lvbrt
