#pragma once
// Standard ray workloads used by benchmarks and cross-checks: one camera ray per pixel,
// shadow rays from hit points to every light, and random segments through a box.

#include <cstdint>
#include <span>
#include <vector>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/geometry/aabb.h"
#include "lvbrt/geometry/ray.h"
#include "lvbrt/scene/scene.h"

namespace lvbrt {

/// One ray through the centre of every pixel, row by row from the top, at the camera's
/// resolution (or width x height when given).
std::vector<Ray> camera_rays(const Camera& camera, int width = 0, int height = 0);

/// For every hit (in order) and every light (inner loop), the segment from the hit point to
/// the light, excluding `epsilon` (relative to the segment length) at both ends.
std::vector<Ray> shadow_rays(std::span<const Ray> rays, std::span<const RayHit> hits,
                             std::span<const PointLight> lights, float epsilon = 1e-4f);

/// `count` segments between two uniformly random points of `box` (a fixed generator: the
/// same rays on every machine for a given seed).
std::vector<Ray> random_rays(const Aabbf& box, std::size_t count, std::uint64_t seed);

}  // namespace lvbrt
