#pragma once
// A seeded random scene for tests that need a whole Scene (the renderer's, the simulator's):
// a triangle soup with random lights (some inside its bounds), seen from outside.

#include <random>

#include "lvbrt/scene/scene.h"

namespace lvbrt::testing {

inline Scene random_scene(std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(-1, 1);
  Scene s;
  s.source = "random";
  const int n = 30 + static_cast<int>(rng() % 200);
  const float size = 0.1f + 0.3f * float(rng() % 4) / 4;
  for (int i = 0; i < n; ++i) {
    const Vec3f c{u(rng), u(rng), u(rng)};
    Triangle t;
    for (int k = 0; k < 3; ++k) {
      t.v[k] = static_cast<std::uint32_t>(s.positions.size());
      s.positions.push_back(c + Vec3f{u(rng), u(rng), u(rng)} * size);
    }
    s.triangles.push_back(t);
  }
  Material m;
  m.specular = Rgb{0.3f, 0.3f, 0.3f};  // some reflection rays, whose hits also use the bits
  m.shininess = 20;
  s.materials = {m};
  s.meshes = {MeshInfo{0, kNoIndex, 0, static_cast<std::uint32_t>(n), FileLoc{"random", 0}}};
  const int lights = 1 + static_cast<int>(rng() % 4);
  for (int i = 0; i < lights; ++i) s.lights.push_back({Vec3d{u(rng) * 2.0, u(rng) * 2.0, u(rng) * 2.0}, Rgb{0.5f, 0.5f, 0.5f}, ""});
  s.camera.from = {3, 2, 4};
  s.camera.at = {0, 0, 0};
  s.camera.width = 40;
  s.camera.height = 30;
  s.camera.fov_y_deg = 45;
  s.ambient = Rgb{0.1f, 0.1f, 0.1f};
  return s;
}

}  // namespace lvbrt::testing
