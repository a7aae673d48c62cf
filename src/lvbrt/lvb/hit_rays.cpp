#include "lvbrt/lvb/hit_rays.h"

#include "lvbrt/geometry/optics.h"
#include "lvbrt/geometry/ray_offset.h"

namespace lvbrt {

HitGeometry hit_geometry(const Scene& scene, const Ray& ray, const RayHit& hit) {
  const Triangle& tri = scene.triangles[hit.triangle];
  const float u = hit.u, v = hit.v, w = 1.0f - u - v;
  const Vec3f& a = scene.positions[tri.v[0]];
  const Vec3f& b = scene.positions[tri.v[1]];
  const Vec3f& c = scene.positions[tri.v[2]];
  HitGeometry g;
  // Barycentric interpolation keeps the point on the triangle's plane to within a few ulps of
  // its coordinates, which is what offset_ray_origin assumes; org + t·dir can be far off it.
  g.position = a * w + b * u + c * v;
  g.epsilon = ray_epsilon(g.position, a, b, c);
  Vec3f ng = normalize(cross(b - a, c - a));
  g.front_face = dot(ng, ray.dir) <= 0;
  if (!g.front_face) ng = -ng;
  g.geometric_normal = ng;
  g.shading_normal = ng;
  if (tri.n[0] != kNoIndex && tri.n[1] != kNoIndex && tri.n[2] != kNoIndex) {
    const Vec3f n = scene.normals[tri.n[0]] * w + scene.normals[tri.n[1]] * u + scene.normals[tri.n[2]] * v;
    const float len = length(n);
    // Opposing corner normals can cancel; keep the geometric normal then.
    if (len > 1e-6f) {
      const Vec3f unit = n / len;
      g.shading_normal = dot(unit, ng) < 0 ? -unit : unit;
    }
  }
  return g;
}

HitToLight toward_light(const HitGeometry& g, const Vec3f& light) {
  HitToLight s;
  const Vec3f to_light = light - g.position;
  const float dist = length(to_light);
  s.to_light_unit = dist > 0 ? to_light / dist : Vec3f{};
  s.n_dot_l = dot(g.shading_normal, s.to_light_unit);
  // Written as the renderer always tested it, so a NaN anywhere counts as facing away.
  s.faces_light = !(!(dist > 0) || dot(g.geometric_normal, to_light) <= 0 || s.n_dot_l <= 0);
  const Vec3f org = offset_ray_origin(g.position, g.geometric_normal, g.epsilon);
  const Vec3f d = light - org;
  const float len = length(d);
  s.ray.org = org;
  s.ray.dir = len > 0 ? d / len : s.to_light_unit;
  s.ray.tmin = g.epsilon;
  s.ray.tmax = len * (1.0f - 1e-5f);  // never the light's own position
  return s;
}

SecondaryRays secondary_rays(const Material& m, const HitGeometry& g, const Vec3f& d, const Rgb& weight,
                             float min_weight) {
  SecondaryRays out;
  const Vec3f& ng = g.geometric_normal;
  const Vec3f& ns = g.shading_normal;
  Rgb reflection_weight = weight * m.specular;
  if (m.transmittance > 0) {
    const Rgb w = weight * m.transmittance;
    const float ior = m.ior > 0 ? m.ior : 1.0f;
    // Entering when the ray hits the front (winding) side, leaving otherwise.
    const float eta = g.front_face ? 1.0f / ior : ior;
    std::optional<Vec3f> t = refract(d, ns, eta);
    if (t && dot(*t, ng) >= 0) t = refract(d, ng, eta);  // shading normal bent it outwards
    if (!t) {
      out.total_internal_reflection = true;
      reflection_weight += w;  // total internal reflection: the refracted share reflects
    } else if (max_component(w) >= min_weight) {
      Ray ray;
      ray.org = offset_ray_origin(g.position, -ng, g.epsilon);
      ray.dir = *t;
      ray.tmin = g.epsilon;
      out.refraction = SpawnedRay{ray, w};
    } else {
      ++out.cut_off;
    }
  }
  if (max_component(reflection_weight) >= min_weight) {
    Vec3f dir = normalize(reflect(d, ns));
    if (dot(dir, ng) <= 0) dir = normalize(reflect(d, ng));
    Ray ray;
    ray.org = offset_ray_origin(g.position, ng, g.epsilon);
    ray.dir = dir;
    ray.tmin = g.epsilon;
    out.reflection = SpawnedRay{ray, reflection_weight};
  } else if (max_component(reflection_weight) > 0) {
    ++out.cut_off;
  }
  return out;
}

}  // namespace lvbrt
