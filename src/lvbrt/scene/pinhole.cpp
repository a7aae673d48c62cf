#include "lvbrt/scene/pinhole.h"

#include <cmath>
#include <numbers>

namespace lvbrt {

Pinhole::Pinhole(const Camera& camera)
    : eye_(camera.from), hither_(camera.hither), width_(camera.width), height_(camera.height) {
  forward_ = normalize(camera.at - camera.from);
  right_ = normalize(cross(forward_, camera.up));
  up_ = cross(right_, forward_);
  const double half = std::tan(0.5 * camera.fov_y_deg * std::numbers::pi / 180.0);
  // (height - 1) pixel pitches between the top and bottom row centres span 2·tan(fov/2).
  pixel_ = height_ > 1 ? 2.0 * half / (height_ - 1) : 2.0 * half;
}

Ray Pinhole::ray(double x, double y) const {
  const double sx = (x - 0.5 * width_) * pixel_;
  const double sy = (0.5 * height_ - y) * pixel_;
  const Vec3d d = normalize(forward_ + right_ * sx + up_ * sy);
  Ray r;
  r.org = Vec3f(eye_);
  r.dir = Vec3f(d);
  r.tmin = static_cast<float>(hither_ / dot(d, forward_));
  return r;
}

}  // namespace lvbrt
