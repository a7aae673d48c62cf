#pragma once
// A static snapshot: everything in world space at one time, as acceleration structures,
// renderers and the LVB preprocess consume it.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lvbrt/base/error.h"
#include "lvbrt/geometry/aabb.h"
#include "lvbrt/geometry/triangle.h"
#include "lvbrt/geometry/vec.h"
#include "lvbrt/scene/camera.h"
#include "lvbrt/scene/color.h"
#include "lvbrt/scene/light.h"
#include "lvbrt/scene/material.h"
#include "lvbrt/scene/scene_description.h"
#include "lvbrt/scene/texture.h"

namespace lvbrt {

/// Indices into Scene::positions / normals / uvs; n and t are kNoIndex when absent.
struct Triangle {
  std::array<std::uint32_t, 3> v{};
  std::array<std::uint32_t, 3> n{kNoIndex, kNoIndex, kNoIndex};
  std::array<std::uint32_t, 3> t{kNoIndex, kNoIndex, kNoIndex};
  std::uint32_t mesh = 0;  ///< index into Scene::meshes
};

/// A run of consecutive triangles sharing material and texture.
struct MeshInfo {
  std::uint32_t material = 0;
  std::uint32_t texture = kNoIndex;
  std::uint32_t first_triangle = 0;
  std::uint32_t triangle_count = 0;
  FileLoc loc;
};

struct SnapshotStats {
  std::uint64_t hidden_triangles = 0;      ///< under an invisible `x` block at this time
  std::uint64_t degenerate_dropped = 0;    ///< zero area after transformation to float
};

struct Scene {
  std::string source;
  double time = 0;
  std::vector<Vec3f> positions;
  std::vector<Vec3f> normals;  ///< unit length
  std::vector<Vec2f> uvs;
  std::vector<Triangle> triangles;
  std::vector<MeshInfo> meshes;
  std::vector<Material> materials;
  std::vector<std::shared_ptr<const Texture>> textures;
  std::vector<PointLight> lights;
  Camera camera;
  Rgb ambient{1, 1, 1};
  Rgb background{0, 0, 0};
  SnapshotStats stats;

  const Material& material_of(std::uint32_t triangle) const {
    return materials[meshes[triangles[triangle].mesh].material];
  }
  /// Box of all triangle vertices (empty when there are no triangles).
  Aabbf bounds() const;
  /// Light positions in light order (what the LVB preprocess takes).
  std::vector<Vec3d> light_positions() const {
    std::vector<Vec3d> out;
    for (const PointLight& l : lights) out.push_back(l.position);
    return out;
  }
  /// Light positions rounded to float, as the renderer's shadow rays aim at them (what the
  /// visibility classes and the shadow cache take).
  std::vector<Vec3f> light_positions_float() const {
    std::vector<Vec3f> out;
    for (const PointLight& l : lights) out.push_back(Vec3f(l.position));
    return out;
  }
  /// The corners of every triangle, in triangle order (what acceleration structures take).
  std::vector<TriangleVertices> triangle_vertices() const;
};

/// Evaluates the description at time t (transforms, visibility, `tpa`, camera, lights).
Scene snapshot(const SceneDescription& description, double t);

}  // namespace lvbrt
