#pragma once
// The ray engines the renderer can trace with. The renderer is a template over the engine, so
// the per-ray calls are direct (inlinable) calls, not virtual ones; the engine is chosen once
// per render (renderer.h).

#include <concepts>
#include <cstdint>
#include <span>

#include "lvbrt/accel/embree_scene.h"
#include "lvbrt/accel/kdtree.h"
#include "lvbrt/geometry/ray.h"

namespace lvbrt {

/// Closest hit and any hit on [ray.tmin, ray.tmax]. RayHit::triangle indexes Scene::triangles;
/// RayHit::leaf is the engine's leaf id (kNoHit when it has none).
/// The batch forms answer many rays on the calling thread, each exactly as the single call.
template <class E>
concept RayEngine = requires(const E& e, const Ray& r, std::span<const Ray> rays, std::span<RayHit> hits,
                             std::span<std::uint8_t> blocked) {
  { e.intersect(r) } -> std::same_as<RayHit>;
  { e.occluded(r) } -> std::same_as<bool>;
  e.intersect(rays, hits);
  e.occluded(rays, blocked);
  { E::kName } -> std::convertible_to<const char*>;
};

/// Our SAH kd-tree; hits carry the leaf id that LVB culling keys on.
class KdTreeEngine {
 public:
  static constexpr const char* kName = "kdtree";
  explicit KdTreeEngine(const KdTree& tree) : tree_(&tree) {}
  RayHit intersect(const Ray& ray) const { return tree_->intersect(ray); }
  bool occluded(const Ray& ray) const { return tree_->occluded(ray); }
  /// Many rays on the calling thread: coherent ones (a tile's primary rays in image order, its
  /// shadow rays to one light) go as packets; each result equals the single-ray call's.
  void intersect(std::span<const Ray> rays, std::span<RayHit> hits) const { tree_->intersect_serial(rays, hits); }
  void occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const { tree_->occluded_serial(rays, blocked); }
  /// The occluded() batch answering with each ray's blocking triangle (kNoHit: clear).
  void occluders(std::span<const Ray> rays, std::span<std::uint32_t> triangles) const {
    tree_->occluders_serial(rays, triangles);
  }
  const KdTree& tree() const { return *tree_; }

 private:
  const KdTree* tree_;
};

/// Embree 3 (the reference engine); hits have no leaf id.
class EmbreeEngine {
 public:
  static constexpr const char* kName = "embree";
  explicit EmbreeEngine(const EmbreeScene& scene) : scene_(&scene) {}
  RayHit intersect(const Ray& ray) const { return scene_->intersect(ray); }
  bool occluded(const Ray& ray) const { return scene_->occluded(ray); }
  /// Many rays on the calling thread, one at a time (the same interface as KdTreeEngine's).
  void intersect(std::span<const Ray> rays, std::span<RayHit> hits) const {
    for (std::size_t i = 0; i < rays.size(); ++i) hits[i] = scene_->intersect(rays[i]);
  }
  void occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const {
    for (std::size_t i = 0; i < rays.size(); ++i) blocked[i] = scene_->occluded(rays[i]) ? 1 : 0;
  }
  /// rtcOccluded1 with the triangle Embree accepted as the blocker (kNoHit: clear).
  void occluders(std::span<const Ray> rays, std::span<std::uint32_t> triangles) const {
    for (std::size_t i = 0; i < rays.size(); ++i) triangles[i] = scene_->occluder(rays[i]);
  }

 private:
  const EmbreeScene* scene_;
};

/// An engine whose any-hit queries can also name the triangle that blocked each ray.
template <class E>
concept OccluderEngine = RayEngine<E> && requires(const E& e, std::span<const Ray> rays, std::span<std::uint32_t> tris) {
  e.occluders(rays, tris);
};

static_assert(RayEngine<KdTreeEngine> && RayEngine<EmbreeEngine>);
static_assert(OccluderEngine<KdTreeEngine> && OccluderEngine<EmbreeEngine>);

}  // namespace lvbrt
