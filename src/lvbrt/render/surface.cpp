#include "lvbrt/render/surface.h"

#include "lvbrt/render/optics.h"
#include "lvbrt/render/texture_sampler.h"

namespace lvbrt {

SurfacePoint surface_at(const Scene& scene, const Ray& ray, const RayHit& hit) {
  const Triangle& tri = scene.triangles[hit.triangle];
  const MeshInfo& mesh = scene.meshes[tri.mesh];
  const float u = hit.u, v = hit.v, w = 1.0f - u - v;
  const Vec3f& a = scene.positions[tri.v[0]];
  const Vec3f& b = scene.positions[tri.v[1]];
  const Vec3f& c = scene.positions[tri.v[2]];
  SurfacePoint s;
  // Barycentric interpolation keeps the point on the triangle's plane to within a few ulps of
  // its coordinates, which is what offset_ray_origin assumes; org + t·dir can be far off it.
  s.position = a * w + b * u + c * v;
  s.epsilon = ray_epsilon(s.position, a, b, c);
  Vec3f ng = normalize(cross(b - a, c - a));
  s.front_face = dot(ng, ray.dir) <= 0;
  if (!s.front_face) ng = -ng;
  s.geometric_normal = ng;
  s.shading_normal = ng;
  if (tri.n[0] != kNoIndex && tri.n[1] != kNoIndex && tri.n[2] != kNoIndex) {
    const Vec3f n = scene.normals[tri.n[0]] * w + scene.normals[tri.n[1]] * u + scene.normals[tri.n[2]] * v;
    const float len = length(n);
    // Opposing corner normals can cancel; keep the geometric normal then.
    if (len > 1e-6f) s.shading_normal = face_toward(n / len, ng);
  }
  s.material = &scene.materials[mesh.material];
  if (mesh.texture != kNoIndex && tri.t[0] != kNoIndex && tri.t[1] != kNoIndex && tri.t[2] != kNoIndex &&
      scene.textures[mesh.texture]) {
    const Vec2f& ta = scene.uvs[tri.t[0]];
    const Vec2f& tb = scene.uvs[tri.t[1]];
    const Vec2f& tc = scene.uvs[tri.t[2]];
    const Vec2f uv{ta.x * w + tb.x * u + tc.x * v, ta.y * w + tb.y * u + tc.y * v};
    s.texture = sample_texture(*scene.textures[mesh.texture], uv);
  }
  return s;
}

}  // namespace lvbrt
