#include "lvbrt/lvb/shaft.h"

#include <cmath>

namespace lvbrt {
namespace {

// Minimum of n·x over the box widened by `margin`, plus d.
double min_signed_distance(const Plane& p, const Aabbd& b, double margin) {
  double s = p.d;
  for (int k = 0; k < 3; ++k) s += p.n[k] * (p.n[k] > 0 ? b.lo[k] - margin : b.hi[k] + margin);
  return s;
}

}  // namespace

Shaft::Shaft(const Vec3d& light, const Aabbd& leaf_box, double margin) : light_(light), margin_(margin) {
  Aabbd box = leaf_box;
  for (int k = 0; k < 3; ++k) {
    box.lo[k] -= margin;
    box.hi[k] += margin;
  }
  ray_box_ = box;
  ray_box_.extend(light);
  // A box flat on an axis whose slab does not contain the light: one pyramid with an open base.
  int flat = -1;
  for (int k = 0; k < 3 && flat < 0; ++k)
    if (leaf_box.lo[k] == leaf_box.hi[k] && (light[k] < box.lo[k] || light[k] > box.hi[k])) flat = k;
  if (flat >= 0) {
    box.lo[flat] = box.hi[flat] = leaf_box.lo[flat];
    open_base_ = OpenBase{flat, leaf_box.lo[flat], light[flat] > leaf_box.lo[flat]};
  }
  for (int k = 0; k < 3; ++k) {
    if (flat >= 0 && k != flat) continue;
    if (light[k] >= box.lo[k] && light[k] <= box.hi[k]) continue;  // slab contains the light
    const bool high = light[k] > box.hi[k];
    const double face = high ? box.hi[k] : box.lo[k];
    // Corners of the face that faces the light, in cyclic order.
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    std::array<Vec3d, 4> corner;
    const double ua[4] = {box.lo[a], box.hi[a], box.hi[a], box.lo[a]};
    const double ub[4] = {box.lo[b], box.lo[b], box.hi[b], box.hi[b]};
    for (int c = 0; c < 4; ++c) {
      corner[c][k] = face;
      corner[c][a] = ua[c];
      corner[c][b] = ub[c];
    }
    Frustum& f = frustums_[frustum_count_++];
    f.base = corner;
    const Vec3d face_center = (corner[0] + corner[2]) * 0.5;
    for (int c = 0; c < 4; ++c) {
      Vec3d n = cross(corner[c] - light, corner[(c + 1) % 4] - light);
      const double len = length(n);
      n = len > 0 ? n / len : n;
      Plane& p = f.planes[c];
      p.n = n;
      p.d = -dot(n, light);
      // Outward: the face centre must be on the inner side.
      if (dot(p.n, face_center) + p.d > 0) {
        p.n = -p.n;
        p.d = -p.d;
      }
    }
    // Base plane: the frustum lies on the light's side of the face.
    Plane& base = f.planes[4];
    base.n = Vec3d{0, 0, 0};
    base.n[k] = high ? -1.0 : 1.0;
    base.d = high ? face : -face;
  }
}

bool Shaft::candidate(const Aabbd& b) const {
  for (int k = 0; k < 3; ++k)
    if (b.hi[k] + margin_ < ray_box_.lo[k] || b.lo[k] - margin_ > ray_box_.hi[k]) return false;
  return true;
}

bool Shaft::behind_open_base(const Aabbd& b) const {
  // Exact float comparison, no margin: a box touching the base plane from behind is out.
  const int k = open_base_.axis;
  return k >= 0 && (open_base_.light_above ? b.hi[k] <= open_base_.face : b.lo[k] >= open_base_.face);
}

bool Shaft::may_intersect(const Aabbd& b) const {
  if (behind_open_base(b)) return false;
  for (int i = 0; i < frustum_count_; ++i) {
    bool outside = false;
    for (const Plane& p : frustums_[i].planes)
      if (min_signed_distance(p, b, margin_) > margin_) {
        outside = true;
        break;
      }
    if (!outside) return true;
  }
  return false;
}

bool Shaft::point_inside(const Frustum& f, const Vec3d& p) const {
  for (const Plane& plane : f.planes)
    if (dot(plane.n, p) + plane.d > margin_) return false;
  return true;
}

bool Shaft::blocks(const Aabbd& b, BlockerTest test) const {
  if (test == BlockerTest::kConservative) return may_intersect(b);
  if (behind_open_base(b)) return false;
  Aabbd w = b;  // widened as may_intersect() widens it
  for (int k = 0; k < 3; ++k) {
    w.lo[k] -= margin_;
    w.hi[k] += margin_;
  }
  const auto corner = [&](int c) { return Vec3d{c & 1 ? w.hi.x : w.lo.x, c & 2 ? w.hi.y : w.lo.y, c & 4 ? w.hi.z : w.lo.z}; };
  const auto in_box = [&](const Vec3d& p) {
    for (int k = 0; k < 3; ++k)
      if (p[k] < w.lo[k] || p[k] > w.hi[k]) return false;
    return true;
  };
  for (int i = 0; i < frustum_count_; ++i) {
    const Frustum& f = frustums_[i];
    switch (test) {
      case BlockerTest::kCentre:
        if (point_inside(f, (w.lo + w.hi) * 0.5)) return true;
        break;
      case BlockerTest::kAllCorners: {
        bool all = true;
        for (int c = 0; c < 8 && all; ++c) all = point_inside(f, corner(c));
        if (all) return true;
        break;
      }
      case BlockerTest::kNaive:
        for (int c = 0; c < 8; ++c)
          if (point_inside(f, corner(c))) return true;
        if (in_box(light_)) return true;
        for (const Vec3d& v : f.base)
          if (in_box(v)) return true;
        break;
      case BlockerTest::kConservative:
        break;
    }
  }
  return false;
}

}  // namespace lvbrt
