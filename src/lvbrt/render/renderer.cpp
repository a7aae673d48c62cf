#include "lvbrt/render/renderer.h"

namespace lvbrt {

// The two instantiations of the integrator with the plain shadow policy.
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

}  // namespace lvbrt
