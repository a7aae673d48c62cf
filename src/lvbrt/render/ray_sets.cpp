#include "lvbrt/render/ray_sets.h"

#include "lvbrt/base/splitmix64.h"
#include "lvbrt/scene/pinhole.h"

namespace lvbrt {

std::vector<Ray> camera_rays(const Camera& camera, int width, int height) {
  Camera cam = camera;
  if (width > 0) cam.width = width;
  if (height > 0) cam.height = height;
  const Pinhole pinhole(cam);
  std::vector<Ray> rays;
  rays.reserve(static_cast<std::size_t>(cam.width) * cam.height);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) rays.push_back(pinhole.ray(x + 0.5, y + 0.5));
  return rays;
}

std::vector<Ray> shadow_rays(std::span<const Ray> rays, std::span<const RayHit> hits,
                             std::span<const PointLight> lights, float epsilon) {
  std::vector<Ray> out;
  for (std::size_t i = 0; i < hits.size(); ++i) {
    if (!hits[i].hit()) continue;
    const Vec3f p = rays[i].org + rays[i].dir * hits[i].t;
    for (const PointLight& light : lights) {
      Ray s;
      s.org = p;
      s.dir = Vec3f(light.position) - p;
      s.tmin = epsilon;
      s.tmax = 1.0f - epsilon;
      out.push_back(s);
    }
  }
  return out;
}

std::vector<Ray> random_rays(const Aabbf& box, std::size_t count, std::uint64_t seed) {
  SplitMix64 rng(seed);
  const auto uniform = [&] { return rng.uniform(); };
  const auto point = [&] {
    const Vec3f e = box.extent();
    const float x = uniform(), y = uniform(), z = uniform();
    return Vec3f{box.lo.x + x * e.x, box.lo.y + y * e.y, box.lo.z + z * e.z};
  };
  std::vector<Ray> rays(count);
  for (Ray& r : rays) {
    r.org = point();
    const Vec3f q = point();
    r.dir = q - r.org;
    r.tmin = 0;
    r.tmax = 1;
  }
  return rays;
}

}  // namespace lvbrt
