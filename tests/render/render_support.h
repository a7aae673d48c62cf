#pragma once
// Shared by the render tests: scenes loaded once per test binary with both engines built, and
// small helpers on images.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "lvbrt/accel/embree_scene.h"
#include "lvbrt/accel/kdtree.h"
#include "lvbrt/io/scene_loader.h"
#include "lvbrt/render/image.h"
#include "lvbrt/render/renderer.h"

namespace lvbrt::testing {

/// A snapshot at t = 0 with the camera resolution replaced, and both engines over it.
struct PreparedScene {
  Scene scene;
  std::vector<TriangleVertices> triangles;
  KdTree kdtree;
  std::unique_ptr<EmbreeScene> embree;
};

/// Loads `spec` once per (spec, width, height) for the whole test binary.
inline const PreparedScene& prepared_scene(const std::string& spec, int width, int height) {
  static std::map<std::string, std::unique_ptr<PreparedScene>> cache;
  const std::string key = spec + "@" + std::to_string(width) + "x" + std::to_string(height);
  auto& slot = cache[key];
  if (!slot) {
    // Scenes at other resolutions share the geometry: build it once per spec.
    static std::map<std::string, std::unique_ptr<PreparedScene>> geometry;
    auto& base = geometry[spec];
    if (!base) {
      base = std::make_unique<PreparedScene>();
      Diagnostics diagnostics;
      base->scene = snapshot(load_scene(spec, {}, diagnostics), 0);
      base->triangles = base->scene.triangle_vertices();
      base->kdtree = KdTree::build(base->triangles);
      base->embree = std::make_unique<EmbreeScene>(base->triangles);
    }
    slot = std::make_unique<PreparedScene>();
    slot->scene = base->scene;
    slot->scene.camera.width = width;
    slot->scene.camera.height = height;
    slot->kdtree = base->kdtree;
    slot->embree = std::make_unique<EmbreeScene>(base->triangles);
  }
  return *slot;
}

inline std::size_t non_finite_pixels(const Image& image) {
  std::size_t n = 0;
  for (const Rgb& p : image.pixels) n += !(std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b));
  return n;
}

}  // namespace lvbrt::testing
