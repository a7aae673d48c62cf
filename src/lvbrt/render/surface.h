#pragma once
// What the shader needs to know about a ray hit: position, normals, texture colour, material.

#include <cstdint>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/geometry/ray.h"
#include "lvbrt/lvb/hit_rays.h"
#include "lvbrt/scene/scene.h"

namespace lvbrt {

/// The hit's geometry (lvb/hit_rays.h) and what shading adds: material and texture colour.
struct SurfacePoint : HitGeometry {
  const Material* material = nullptr;
  Rgb texture{1, 1, 1};    ///< linear texture colour (white when untextured)
};

/// The surface at `hit` (which must be a hit) of `ray` in `scene`.
SurfacePoint surface_at(const Scene& scene, const Ray& ray, const RayHit& hit);

}  // namespace lvbrt
