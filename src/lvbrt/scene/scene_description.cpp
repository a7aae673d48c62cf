#include "lvbrt/scene/scene_description.h"

#include "lvbrt/base/diagnostics.h"

namespace lvbrt {

std::uint32_t SceneDescription::find_animation(const std::string& name) const {
  for (std::size_t i = 0; i < animations.size(); ++i)
    if (animations[i].name == name) return static_cast<std::uint32_t>(i);
  return kNoIndex;
}

Camera SceneDescription::camera_at(double t) const {
  Camera cam = camera;
  if (camera_animation == kNoIndex) return cam;
  const Animation& anim = animations[camera_animation];
  if (anim.translation) cam.from = anim.translation->evaluate(t);
  if (anim.rotation) {
    // The camera looks down its local -z with +y up (aff-format.md §5.4).
    const Transform r = Transform::rotate(anim.rotation->evaluate(t));
    cam.at = cam.from + normalize(r.apply_vector({0, 0, -1}));
    cam.up = normalize(r.apply_vector({0, 1, 0}));
  } else {
    cam.at = cam.from + normalize(camera.at - camera.from);
  }
  return cam;
}

std::vector<PointLight> SceneDescription::lights_at(double t) const {
  std::vector<PointLight> out;
  out.reserve(lights.size());
  for (const LightSource& src : lights) {
    PointLight light = src.light;
    if (src.animation != kNoIndex && animations[src.animation].translation)
      light.position = animations[src.animation].translation->evaluate(t);
    out.push_back(light);
  }
  return out;
}

std::uint64_t SceneDescription::triangle_count() const {
  std::uint64_t n = animated_triangles.size();
  for (const MeshSource& m : meshes) n += m.triangles.size();
  return n;
}

void add_triangle(MeshSource& mesh, const MeshTriangle& tri, LoadStats& stats,
                  Diagnostics& diagnostics) {
  ++stats.triangles_in_files;
  if (is_zero_area(mesh.positions[tri.v[0]], mesh.positions[tri.v[1]], mesh.positions[tri.v[2]])) {
    ++stats.zero_area_dropped;
    diagnostics.warn("zero-area-triangle", mesh.loc, "zero-area triangles dropped");
    return;
  }
  mesh.triangles.push_back(tri);
}

}  // namespace lvbrt
