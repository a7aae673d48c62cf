#include "lvbrt/render/class_shadow_policy.h"

namespace lvbrt {

ClassShadowPolicy::ClassShadowPolicy(const ClassTable& table, const KdTree* verify_tree)
    : table_(table), verify_tree_(verify_tree), local_(std::vector<ClassLightCounts>(table.light_count())) {}

ShadowDecision ClassShadowPolicy::decide(const ShadowQuery& q, Ray& ray) const {
  ClassLightCounts& c = local_.local()[q.light];
  switch (table_.lookup(q.triangle, q.light, q.u, q.v)) {
    case ShadowClass::kLit:
      ++c.decided_lit;
      if (verify_tree_) c.wrong_lit += verify_tree_->occluded(ray);
      return ShadowDecision::kLit;
    case ShadowClass::kShadowed:
      ++c.decided_shadowed;
      if (verify_tree_) c.wrong_shadowed += !verify_tree_->occluded(ray);
      return ShadowDecision::kOccluded;
    case ShadowClass::kTest:
      break;
  }
  ++c.traced;
  return ShadowDecision::kTrace;
}

std::vector<ClassLightCounts> ClassShadowPolicy::counts() const {
  std::vector<ClassLightCounts> total(table_.light_count());
  for (const auto& part : local_)
    for (std::size_t l = 0; l < total.size(); ++l) {
      total[l].decided_lit += part[l].decided_lit;
      total[l].decided_shadowed += part[l].decided_shadowed;
      total[l].traced += part[l].traced;
      total[l].wrong_lit += part[l].wrong_lit;
      total[l].wrong_shadowed += part[l].wrong_shadowed;
    }
  return total;
}

}  // namespace lvbrt
