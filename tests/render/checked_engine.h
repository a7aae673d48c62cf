#pragma once
// A ray engine for render tests that traces every ray with both the kd-tree and Embree and
// judges each ray they disagree on in exact arithmetic (support/ray_judge.h). It answers with
// the kd-tree's result (kOurs: every ray of our render is checked), or with Embree's where it
// differs from ours only by rounding at an edge (kEmbreeCorrected: Embree's wrong answers and
// its choices among exactly tied triangles, which ours resolves to the lowest index, replaced;
// what then still differs from our image is rounding alone).

#include <atomic>
#include <cmath>
#include <mutex>
#include <string>
#include <vector>

#include "lvbrt/render/ray_engine.h"
#include "support/ray_judge.h"

namespace lvbrt::testing {

struct CheckedTally {
  std::atomic<std::uint64_t> rays{0}, disagreements{0};
  std::atomic<std::uint64_t> ties{0};  // both exact: another of the triangles hit at exactly the same t
  std::atomic<std::uint64_t> kd_exact{0}, kd_beside_edge{0}, kd_wrong{0};
  std::atomic<std::uint64_t> embree_exact{0}, embree_beside_edge{0}, embree_wrong{0};
  std::mutex mutex;
  std::vector<std::string> kd_wrong_examples;  // the first few, for the failure message

  void add(Verdict ours, Verdict theirs, const std::string& detail) {
    ++disagreements;
    ++(ours == Verdict::kExact ? kd_exact : ours == Verdict::kBesideEdge ? kd_beside_edge : kd_wrong);
    ++(theirs == Verdict::kExact ? embree_exact : theirs == Verdict::kBesideEdge ? embree_beside_edge : embree_wrong);
    ties += ours == Verdict::kExact && theirs == Verdict::kExact;
    if (ours != Verdict::kWrong) return;
    const std::lock_guard lock(mutex);
    if (kd_wrong_examples.size() < 5) kd_wrong_examples.push_back(detail);
  }
};

enum class CheckedAnswer { kOurs, kEmbreeCorrected };

class CheckedEngine {
 public:
  static constexpr const char* kName = "checked";
  CheckedEngine(const KdTree& tree, const EmbreeScene& embree, CheckedAnswer answer, CheckedTally& tally)
      : kd_(tree), embree_(embree), answer_(answer), tally_(&tally) {}

  RayHit intersect(const Ray& ray) const {
    ++tally_->rays;
    const RayHit a = kd_.intersect(ray), b = embree_.intersect(ray);
    const bool same = a.hit() == b.hit() &&
                      (!a.hit() || (a.triangle == b.triangle && std::abs(a.t - b.t) <= 1e-4f * std::abs(a.t)));
    if (same) return answer_ == CheckedAnswer::kOurs ? a : b;
    const auto& tris = kd_.tree().triangles();
    const Judgement ours = judge_closest(tris, ray, a), theirs = judge_closest(tris, ray, b);
    tally_->add(ours.verdict, theirs.verdict, ours.detail);
    return answer_ == CheckedAnswer::kEmbreeCorrected && theirs.verdict == Verdict::kBesideEdge ? b : a;
  }
  bool occluded(const Ray& ray) const {
    ++tally_->rays;
    const bool a = kd_.occluded(ray), b = embree_.occluded(ray);
    if (a == b) return a;
    const auto& tris = kd_.tree().triangles();
    const Judgement ours = judge_occluded(tris, ray, a), theirs = judge_occluded(tris, ray, b);
    tally_->add(ours.verdict, theirs.verdict, ours.detail);
    return answer_ == CheckedAnswer::kEmbreeCorrected && theirs.verdict == Verdict::kBesideEdge ? b : a;
  }
  void intersect(std::span<const Ray> rays, std::span<RayHit> hits) const {
    for (std::size_t i = 0; i < rays.size(); ++i) hits[i] = intersect(rays[i]);
  }
  void occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const {
    for (std::size_t i = 0; i < rays.size(); ++i) blocked[i] = occluded(rays[i]) ? 1 : 0;
  }

 private:
  KdTreeEngine kd_;
  EmbreeEngine embree_;
  CheckedAnswer answer_;
  CheckedTally* tally_;
};

static_assert(RayEngine<CheckedEngine>);

}  // namespace lvbrt::testing
