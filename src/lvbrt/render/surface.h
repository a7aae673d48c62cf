#pragma once
// What the shader needs to know about a ray hit: position, normals, texture colour, material.

#include <cstdint>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/geometry/ray.h"
#include "lvbrt/scene/scene.h"

namespace lvbrt {

struct SurfacePoint {
  Vec3f position;          ///< interpolated from the triangle's corners (not org + t·dir)
  Vec3f geometric_normal;  ///< unit, facing the incoming ray
  Vec3f shading_normal;    ///< unit, interpolated when the triangle has normals, on the side of geometric_normal
  float epsilon = 0;       ///< self-intersection margin (ray_epsilon, optics.h)
  bool front_face = true;  ///< the ray hit the side the winding's normal (b-a)x(c-a) points to
  const Material* material = nullptr;
  Rgb texture{1, 1, 1};    ///< linear texture colour (white when untextured)
};

/// The surface at `hit` (which must be a hit) of `ray` in `scene`.
SurfacePoint surface_at(const Scene& scene, const Ray& ray, const RayHit& hit);

}  // namespace lvbrt
