#include "lvbrt/render/shadow_workload.h"

#include <tbb/enumerable_thread_specific.h>

#include "lvbrt/render/whitted.h"

namespace lvbrt {
namespace {

// Answers "occluded" so that no shadow ray is traced while the tests are collected.
class RecordingPolicy {
 public:
  ShadowDecision decide(const ShadowQuery& query, Ray& ray) const {
    local_.local().push_back({query, ray});
    return ShadowDecision::kOccluded;
  }
  std::vector<ShadowTest> take() const {
    std::vector<ShadowTest> all;
    for (const auto& part : local_) all.insert(all.end(), part.begin(), part.end());
    return all;
  }

 private:
  mutable tbb::enumerable_thread_specific<std::vector<ShadowTest>> local_;
};

static_assert(ShadowPolicy<RecordingPolicy>);

}  // namespace

std::vector<ShadowTest> record_shadow_tests(const Scene& scene, const KdTree& tree, const RenderOptions& options) {
  const RecordingPolicy recorder;
  render_whitted(scene, KdTreeEngine(tree), options, recorder);
  return recorder.take();
}

}  // namespace lvbrt
