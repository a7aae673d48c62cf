#include "lvbrt/render/surface.h"

#include "lvbrt/render/texture_sampler.h"

namespace lvbrt {

SurfacePoint surface_at(const Scene& scene, const Ray& ray, const RayHit& hit) {
  const Triangle& tri = scene.triangles[hit.triangle];
  const MeshInfo& mesh = scene.meshes[tri.mesh];
  const float u = hit.u, v = hit.v, w = 1.0f - u - v;
  SurfacePoint s{hit_geometry(scene, ray, hit)};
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
