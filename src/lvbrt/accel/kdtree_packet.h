#pragma once
// Batch kd-tree queries: rays are grouped by direction into packets of kPacketWidth that
// traverse the tree together (Wald's packet kd-tree traversal), every lane making exactly the
// decisions its ray makes alone, so each result is identical to KdTree::intersect/occluded of
// that ray. Incoherent groups are traced one ray at a time.

#include <cstdint>
#include <span>

#include "lvbrt/accel/kdtree.h"

namespace lvbrt::kd_detail {

inline constexpr int kPacketWidth = 8;

/// Results for the rays of one group (1 to kPacketWidth rays) traced as a packet.
void intersect_packet(const KdTree& tree, std::span<const Ray* const> rays, std::span<RayHit*> hits);
void occluded_packet(const KdTree& tree, std::span<const Ray* const> rays, std::span<std::uint8_t*> blocked);
/// The same with each lane's blocking triangle (the one the lane's own walk finds first; kNoHit: none).
void occluders_packet(const KdTree& tree, std::span<const Ray* const> rays, std::span<std::uint32_t*> occluders);

/// Parallel over the rays; groups coherent rays into packets.
void intersect_batch(const KdTree& tree, std::span<const Ray> rays, std::span<RayHit> hits);
void occluded_batch(const KdTree& tree, std::span<const Ray> rays, std::span<std::uint8_t> blocked);
/// The same on the calling thread.
void intersect_serial(const KdTree& tree, std::span<const Ray> rays, std::span<RayHit> hits);
void occluded_serial(const KdTree& tree, std::span<const Ray> rays, std::span<std::uint8_t> blocked);
void occluders_serial(const KdTree& tree, std::span<const Ray> rays, std::span<std::uint32_t> occluders);

}  // namespace lvbrt::kd_detail
