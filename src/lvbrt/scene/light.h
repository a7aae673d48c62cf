#pragma once

#include <string>

#include "lvbrt/geometry/vec.h"
#include "lvbrt/scene/color.h"

namespace lvbrt {

/// Point light in world coordinates (aff-format.md §3.3, §6).
struct PointLight {
  Vec3d position;
  Rgb color{1, 1, 1};
  std::string name;  ///< `la` name; empty for `l` lights
  friend bool operator==(const PointLight&, const PointLight&) = default;
};

}  // namespace lvbrt
