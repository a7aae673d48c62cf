#pragma once

#include <limits>

#include "lvbrt/geometry/vec.h"

namespace lvbrt {

/// A ray segment org + t·dir for t in [tmin, tmax]; dir need not be unit length.
struct Ray {
  Vec3f org;
  float tmin = 0;
  Vec3f dir{0, 0, 1};
  float tmax = std::numeric_limits<float>::infinity();
};

}  // namespace lvbrt
