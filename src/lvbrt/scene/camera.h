#pragma once

#include "lvbrt/geometry/vec.h"

namespace lvbrt {

/// Pinhole camera as the AFF `v` block describes it (aff-format.md §3.1).
struct Camera {
  Vec3d from{0, 0, 1};
  Vec3d at{0, 0, 0};     ///< a point at the image centre
  Vec3d up{0, 1, 0};     ///< need not be perpendicular to at - from
  double fov_y_deg = 45; ///< vertical field of view, degrees
  double hither = 1e-3;  ///< near clipping distance; the far plane is at infinity
  int width = 1920;
  int height = 1080;

  friend bool operator==(const Camera&, const Camera&) = default;
};

}  // namespace lvbrt
