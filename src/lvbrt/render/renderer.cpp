#include "lvbrt/render/renderer.h"

namespace lvbrt {

// The integrator's instantiations: each engine with the plain policy and the culling policies.
RenderResult render(const Scene& scene, const KdTree& tree, const RenderOptions& options,
                    const RenderProgress& progress) {
  return render_whitted(scene, KdTreeEngine(tree), options, TraceAllShadows{}, progress);
}

RenderResult render(const Scene& scene, const KdTree& tree, const RenderOptions& options,
                    const LvbShadowPolicy& lvb, const RenderProgress& progress) {
  return render_whitted(scene, KdTreeEngine(tree), options, lvb, progress);
}

RenderResult render(const Scene& scene, const EmbreeScene& embree, const RenderOptions& options,
                    const RenderProgress& progress) {
  return render_whitted(scene, EmbreeEngine(embree), options, TraceAllShadows{}, progress);
}

RenderResult render(const Scene& scene, const KdTree& tree, const RenderOptions& options,
                    const ClassShadowPolicy& classes, const RenderProgress& progress) {
  return render_whitted(scene, KdTreeEngine(tree), options, classes, progress);
}

RenderResult render(const Scene& scene, const EmbreeScene& embree, const RenderOptions& options,
                    const ClassShadowPolicy& classes, const RenderProgress& progress) {
  return render_whitted(scene, EmbreeEngine(embree), options, classes, progress);
}

RenderResult render(const Scene& scene, const KdTree& tree, const RenderOptions& options,
                    const ShadowCachePolicy& cache, const RenderProgress& progress) {
  return render_whitted(scene, KdTreeEngine(tree), options, cache, progress);
}

RenderResult render(const Scene& scene, const EmbreeScene& embree, const RenderOptions& options,
                    const ShadowCachePolicy& cache, const RenderProgress& progress) {
  return render_whitted(scene, EmbreeEngine(embree), options, cache, progress);
}

}  // namespace lvbrt
