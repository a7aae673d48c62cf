#pragma once
// Embree 3 over the same triangles: the peer that benchmarks compare against and the oracle
// that tests check the kd-tree with.

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/geometry/ray.h"
#include "lvbrt/geometry/triangle.h"

namespace lvbrt {

class EmbreeScene {
 public:
  /// Builds Embree's BVH (default build quality) with `threads` worker threads (0: all).
  explicit EmbreeScene(std::span<const TriangleVertices> triangles, int threads = 0);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  /// rtcIntersect1; `leaf` is left as kNoHit.
  RayHit intersect(const Ray& ray) const;
  /// rtcOccluded1.
  bool occluded(const Ray& ray) const;
  /// rtcOccluded1 answering with the triangle Embree found blocking (kNoHit: none), through a
  /// context filter function that records the hit it accepts. Embree's test is not ours: the
  /// triangle is a candidate (the shadow cache tests it again with the watertight test).
  std::uint32_t occluder(const Ray& ray) const;

  void intersect(std::span<const Ray> rays, std::span<RayHit> hits) const;
  void occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const;

  double build_seconds() const { return build_seconds_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double build_seconds_ = 0;
};

/// The version of the Embree library loaded at run time, e.g. "3.13.5".
std::string embree_version();

}  // namespace lvbrt
