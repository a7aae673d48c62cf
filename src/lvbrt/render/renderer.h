#pragma once
// Entry points of the Whitted renderer for the two engines (compiled once, in renderer.cpp).
// Code that needs another shadow policy (LVB culling) calls render_whitted() from whitted.h.

#include "lvbrt/accel/embree_scene.h"
#include "lvbrt/accel/kdtree.h"
#include "lvbrt/render/class_shadow_policy.h"
#include "lvbrt/render/lvb_shadow_policy.h"
#include "lvbrt/render/render_options.h"
#include "lvbrt/render/shadow_cache.h"
#include "lvbrt/render/whitted.h"
#include "lvbrt/scene/scene.h"

namespace lvbrt {

/// Renders with our kd-tree, which must have been built over scene.triangle_vertices().
RenderResult render(const Scene& scene, const KdTree& tree, const RenderOptions& options,
                    const RenderProgress& progress = {});

/// Renders with our kd-tree and LVB culling (the policy's tree must be `tree`).
RenderResult render(const Scene& scene, const KdTree& tree, const RenderOptions& options,
                    const LvbShadowPolicy& lvb, const RenderProgress& progress = {});

/// Renders with Embree, which must have been built over scene.triangle_vertices().
RenderResult render(const Scene& scene, const EmbreeScene& embree, const RenderOptions& options,
                    const RenderProgress& progress = {});

/// Shadow culling with the per-triangle visibility classes, on either engine.
RenderResult render(const Scene& scene, const KdTree& tree, const RenderOptions& options,
                    const ClassShadowPolicy& classes, const RenderProgress& progress = {});
RenderResult render(const Scene& scene, const EmbreeScene& embree, const RenderOptions& options,
                    const ClassShadowPolicy& classes, const RenderProgress& progress = {});

/// The shadow cache (alone, or after the classes: ShadowCachePolicy's `classes`), on either engine.
RenderResult render(const Scene& scene, const KdTree& tree, const RenderOptions& options,
                    const ShadowCachePolicy& cache, const RenderProgress& progress = {});
RenderResult render(const Scene& scene, const EmbreeScene& embree, const RenderOptions& options,
                    const ShadowCachePolicy& cache, const RenderProgress& progress = {});

}  // namespace lvbrt
