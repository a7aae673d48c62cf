#pragma once
// The point where the renderer decides, per hit and per light, whether to trace a shadow ray.
// The default policy traces every one; LVB culling (issue 5) supplies a policy that answers
// from the leaf's light visibility bits instead, or shortens the ray, and the renderer counts
// each outcome per light (render_stats.h).

#include <concepts>
#include <cstdint>
#include <span>

#include "lvbrt/geometry/ray.h"
#include "lvbrt/geometry/vec.h"

namespace lvbrt {

/// Everything known about one shadow test when it is decided. Built only for hits that face
/// the light (the others are counted as facing away and need no decision).
struct ShadowQuery {
  Vec3f point;             ///< the hit point on the surface (before the origin offset)
  Vec3f geometric_normal;  ///< unit, on the light's side
  std::uint32_t triangle;  ///< index into Scene::triangles
  float u, v;              ///< the hit's barycentrics (weights of corners b and c), which placed `point`
  std::uint32_t leaf;      ///< RayHit::leaf of the hit (kNoHit for engines without leaves)
  std::uint32_t light;     ///< index into Scene::lights
  int depth;               ///< 0 for primary hits, n for the n-th bounce
};

enum class ShadowDecision : std::uint8_t {
  kTrace,     ///< trace `ray` (possibly modified by the policy) with the engine's occluded()
  kLit,       ///< known unoccluded: add the light without a ray
  kOccluded,  ///< known occluded: skip the light without a ray
};

/// decide() is called concurrently from all tiles and must not change shared state.
template <class P>
concept ShadowPolicy = requires(const P& p, const ShadowQuery& q, Ray& r) {
  { p.decide(q, r) } -> std::same_as<ShadowDecision>;
};

/// Traces every shadow ray as proposed: the plain Whitted renderer.
struct TraceAllShadows {
  ShadowDecision decide(const ShadowQuery&, Ray&) const { return ShadowDecision::kTrace; }
};

static_assert(ShadowPolicy<TraceAllShadows>);

/// Answers of a batch of traced shadow rays (one byte per ray): clear, blocked (found by the
/// engine), or blocked by an occluder the policy had cached (no traversal).
inline constexpr std::uint8_t kShadowClear = 0, kShadowBlocked = 1, kShadowCached = 2;

/// A policy that also answers the rays it left to be traced (the shadow cache,
/// shadow_cache.h): trace() fills `answers` for one batch of shadow rays (with their lights),
/// using the engine for what it cannot answer; begin_tile() starts a tile (or a benchmark
/// chunk) of work on the calling thread. Both run on all threads at once, each on its own state.
template <class P, class E>
concept TracesShadowRays = requires(const P& p, const E& e, std::span<const Ray> rays,
                                    std::span<const std::uint32_t> lights, std::span<std::uint8_t> answers) {
  p.begin_tile();
  p.trace(e, rays, lights, answers);
};

/// Starts a tile: the policy's begin_tile() where it has one.
template <class P>
void begin_shadow_tile(const P& policy) {
  if constexpr (requires { policy.begin_tile(); }) policy.begin_tile();
}

/// Answers a batch of shadow rays (a tile's, or a benchmark chunk's): through the policy when
/// it traces them itself, else with one batch call of the engine.
template <class E, class P>
void trace_shadow_batch(const E& engine, const P& policy, std::span<const Ray> rays,
                        std::span<const std::uint32_t> lights, std::span<std::uint8_t> answers) {
  if constexpr (TracesShadowRays<P, E>)
    policy.trace(engine, rays, lights, answers);
  else
    engine.occluded(rays, answers);
}

}  // namespace lvbrt
