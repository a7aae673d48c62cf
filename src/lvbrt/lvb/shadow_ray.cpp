#include "lvbrt/lvb/shadow_ray.h"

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

}  // namespace lvbrt
