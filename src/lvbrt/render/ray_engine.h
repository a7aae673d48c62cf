#pragma once
// The ray engines the renderer can trace with. The renderer is a template over the engine, so
// the per-ray calls are direct (inlinable) calls, not virtual ones; the engine is chosen once
// per render (renderer.h).

#include <concepts>

#include "lvbrt/accel/embree_scene.h"
#include "lvbrt/accel/kdtree.h"
#include "lvbrt/geometry/ray.h"

namespace lvbrt {

/// Closest hit and any hit on [ray.tmin, ray.tmax]. RayHit::triangle indexes Scene::triangles;
/// RayHit::leaf is the engine's leaf id (kNoHit when it has none).
template <class E>
concept RayEngine = requires(const E& e, const Ray& r) {
  { e.intersect(r) } -> std::same_as<RayHit>;
  { e.occluded(r) } -> std::same_as<bool>;
  { E::kName } -> std::convertible_to<const char*>;
};

/// Our SAH kd-tree; hits carry the leaf id that LVB culling keys on.
class KdTreeEngine {
 public:
  static constexpr const char* kName = "kdtree";
  explicit KdTreeEngine(const KdTree& tree) : tree_(&tree) {}
  RayHit intersect(const Ray& ray) const { return tree_->intersect(ray); }
  bool occluded(const Ray& ray) const { return tree_->occluded(ray); }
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

 private:
  const EmbreeScene* scene_;
};

static_assert(RayEngine<KdTreeEngine> && RayEngine<EmbreeEngine>);

}  // namespace lvbrt
