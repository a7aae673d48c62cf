#include "lvbrt/scene/framing.h"

#include <cmath>
#include <numbers>

namespace lvbrt {

Aabbd static_bounds(const SceneDescription& scene) {
  Aabbd box;
  for (const MeshSource& m : scene.meshes) {
    Transform world;
    for (std::uint32_t n = m.node; n != kNoIndex; n = scene.nodes[n].parent)
      world = scene.nodes[n].fixed * world;
    for (const MeshTriangle& tri : m.triangles)
      for (std::uint32_t v : tri.v) box.extend(world.apply_point(m.positions[v]));
  }
  return box;
}

Camera frame_bounds(const Aabbd& bounds, int width, int height, double fov_y_deg) {
  Camera cam;
  cam.width = width;
  cam.height = height;
  cam.fov_y_deg = fov_y_deg;
  const Vec3d center = bounds.empty() ? Vec3d{0, 0, 0} : bounds.center();
  double radius = bounds.empty() ? 1.0 : 0.5 * length(bounds.extent());
  if (radius <= 0) radius = 1.0;
  // The bounding sphere fits the narrower of the two fields of view, with a 10% margin.
  const double half_y = 0.5 * fov_y_deg * std::numbers::pi / 180.0;
  const double aspect = static_cast<double>(width) / height;
  const double half_x = std::atan(std::tan(half_y) * aspect);
  const double distance = 1.1 * radius / std::sin(std::min(half_x, half_y));
  const Vec3d dir = normalize(Vec3d{0.35, 0.3, 1.0});
  cam.at = center;
  cam.from = center + dir * distance;
  cam.up = {0, 1, 0};
  cam.hither = distance * 1e-3;
  return cam;
}

std::vector<PointLight> default_light_rig(const Aabbd& bounds, const Camera& camera) {
  const Vec3d center = bounds.empty() ? Vec3d{0, 0, 0} : bounds.center();
  const double radius = std::max(bounds.empty() ? 1.0 : 0.5 * length(bounds.extent()), 1e-6);
  const Vec3d forward = normalize(camera.at - camera.from);
  const Vec3d right = normalize(cross(forward, camera.up));
  const Vec3d up = cross(right, forward);
  const double d = 3 * radius;
  return {
      {center + (-forward * 0.8 - right * 0.6 + up * 0.8) * d, Rgb{0.8f, 0.8f, 0.8f}, "key"},
      {center + (-forward * 0.8 + right * 0.9 + up * 0.2) * d, Rgb{0.35f, 0.35f, 0.35f}, "fill"},
      {center + (forward * 0.9 + up * 0.9) * d, Rgb{0.3f, 0.3f, 0.3f}, "rim"},
  };
}

}  // namespace lvbrt
