#pragma once
// Primary rays of the AFF/NFF pinhole camera. The vertical field of view spans the centres of
// the top and bottom pixel rows (NFF's definition, aff-format.md §3.1); pixels are square.

#include "lvbrt/geometry/ray.h"
#include "lvbrt/scene/camera.h"

namespace lvbrt {

class Pinhole {
 public:
  explicit Pinhole(const Camera& camera);

  /// Ray through image position (x, y), measured in pixels from the top-left corner of the
  /// image (pixel (i, j) has its centre at (i + 0.5, j + 0.5)). Unit direction; tmin is the
  /// hither distance along the view axis.
  Ray ray(double x, double y) const;

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  Vec3d eye_, forward_, right_, up_;
  double pixel_ = 0;  // size of one pixel on the image plane at distance 1
  double hither_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace lvbrt
