#pragma once
// The rays a hit spawns, as the renderer traces them: the hit's geometry (position, normals,
// self-intersection margin), the shadow ray to a light, and the Whitted reflection and
// refraction rays. Shared by the renderer (render/whitted.h) and the simulator's shader
// (sim/units), so both ask the light visibility bits about the same tests and trace the same
// rays. (Here because lvb is the one module both see that knows hits and scenes.)

#include <optional>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/geometry/ray.h"
#include "lvbrt/scene/scene.h"

namespace lvbrt {

/// Where a ray hit a surface, for shading and for the rays that leave it.
struct HitGeometry {
  Vec3f position;          ///< interpolated from the triangle's corners (not org + t·dir)
  Vec3f geometric_normal;  ///< unit, facing the incoming ray
  Vec3f shading_normal;    ///< unit, interpolated when the triangle has normals, on the side of geometric_normal
  float epsilon = 0;       ///< self-intersection margin (geometry/ray_offset.h)
  bool front_face = true;  ///< the ray hit the side the winding's normal (b-a)x(c-a) points to
};

/// The geometry at `hit` (which must be a hit) of `ray` in `scene`.
HitGeometry hit_geometry(const Scene& scene, const Ray& ray, const RayHit& hit);

/// A hit seen from one light: the shadow ray toward it and what shading needs of the light.
struct HitToLight {
  Ray ray;               ///< origin epsilon off the surface on the lit side, unit direction, tmin = epsilon, tmax short of the light
  Vec3f to_light_unit;   ///< unit direction from the hit point to the light (0 when the light is at the point)
  float n_dot_l = 0;     ///< shading normal . to_light_unit
  bool faces_light = false;  ///< false: the light is behind the surface (geometrically or for the shading normal)
};

/// The shadow test of the hit described by `g` for a point light at `light`. A test that does
/// not face the light needs no ray (the renderer counts it as facing away); its ray is still
/// filled in, for a caller that traces every test (the simulator's paper convention).
HitToLight toward_light(const HitGeometry& g, const Vec3f& light);

/// A secondary ray and its path weight (the product of specular colours and transmittances).
struct SpawnedRay {
  Ray ray;
  Rgb weight;
};

/// The Whitted secondary rays of a hit of material `m` by a ray of direction `dir` and path
/// weight `weight`: refraction (transmittance > 0; on total internal reflection its share
/// joins the reflection) and mirror reflection (specular or the TIR share), each only when its
/// weight reaches `min_weight` (else counted in cut_off).
struct SecondaryRays {
  std::optional<SpawnedRay> refraction, reflection;
  bool total_internal_reflection = false;
  int cut_off = 0;
};
SecondaryRays secondary_rays(const Material& m, const HitGeometry& g, const Vec3f& dir, const Rgb& weight,
                             float min_weight);

}  // namespace lvbrt
