#pragma once

#include <functional>
#include <vector>

#include "lvbrt/geometry/vec.h"

namespace lvbrt {

/// Parameters of one render (the image size and view come from the scene's camera).
struct RenderOptions {
  /// Samples per pixel, on a fixed stratified pattern (sample_pattern()).
  int spp = 1;
  /// Reflection/refraction bounces after the primary hit (0: primary rays and shadows only).
  int max_depth = 5;
  /// Secondary rays whose weight (largest RGB component of the product of specular colours
  /// and transmittances along the path) falls below this are not traced.
  float min_weight = 1.0f / 256.0f;
  /// Tile edge in pixels; tiles are the unit of parallel work.
  int tile_size = 16;
  /// Index of a light whose primary-hit shadow tests are tallied per pixel
  /// (RenderResult::light_map, light_test_map.h); -1: none.
  int light_map = -1;
};

/// Called after each finished tile with (tiles done, tiles in all), from worker threads
/// (concurrently: it must synchronize itself).
using RenderProgress = std::function<void(std::size_t, std::size_t)>;

/// The sub-pixel positions (in [0,1)^2, x right, y down) used for every pixel with `spp`
/// samples: a cols x rows grid (rows = the largest divisor of spp not above sqrt(spp)), each
/// sample at a fixed pseudo-random position inside its cell (the same in every pixel, so the
/// image is deterministic); spp = 1 is the pixel centre.
std::vector<Vec2f> sample_pattern(int spp);

}  // namespace lvbrt
