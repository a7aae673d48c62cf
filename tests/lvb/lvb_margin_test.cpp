// The LVB margin at the scale at which it matters: a blocker that sits outside the shaft of a
// leaf's box by less than the renderer's shadow-ray origin offset, where only the margin
// makes the bit 1. At coordinates near 1, 1e3 and 1e6, checked with the renderer's own
// shadow rays in exact arithmetic (culled_pair_check.h), with no slack.

#include <gtest/gtest.h>

#include <random>

#include "culled_pair_check.h"
#include "lvbrt/lvb/lvb_builder.h"
#include "lvbrt/lvb/shaft.h"

namespace lvbrt {
namespace {

// A flat receiver R = (0,0,0) (k,0,0) (k,0,k) at y = 0 and a light at k (-10, 1, 0.5), low on
// the far side of R's edge x = k. The shadow ray from a point p of that edge starts eps =
// 2^-16 k above it (the renderer's offset along the normal) and runs above the shaft's side
// plane through the edge and the light, by 0.9 eps where it crosses x = -0.1 k. A small
// vertical blocker there reaches from 0.3 eps to 3 eps above that plane: it blocks the ray
// and its box lies outside the unwidened shaft.
struct SliverScene {
  double k;
  std::vector<TriangleVertices> tris;
  Vec3d light;
  Vec3f edge_point;

  explicit SliverScene(double scale) : k(scale) {
    const float kf = static_cast<float>(k);
    tris.push_back({{0, 0, 0}, {kf, 0, 0}, {kf, 0, kf}});
    light = Vec3d{-10, 1, 0.5} * k;
    edge_point = Vec3f(Vec3d{k, 0, 0.5 * k});
    const double eps = double(kRayEpsilon) * k;
    const double x = -0.1 * k, plane_y = 0.1 * k;  // the side plane at x: y = (k - x) / 11
    tris.push_back({Vec3f(Vec3d{x, plane_y + 0.3 * eps, 0.4 * k}), Vec3f(Vec3d{x, plane_y + 0.3 * eps, 0.6 * k}),
                    Vec3f(Vec3d{x, plane_y + 3 * eps, 0.5 * k})});
  }
  KdTree tree() const {
    KdTreeConfig config;
    config.max_leaf_triangles = 1;  // the receiver and the blocker in leaves of their own
    return KdTree::build(tris, config);
  }
};

std::uint32_t leaf_holding_only(const KdTree& tree, std::uint32_t tri) {
  for (std::uint32_t i = 0; i < tree.leaves().size(); ++i) {
    const auto own = tree.leaf_triangles(i);
    if (own.size() == 1 && own[0] == tri) return i;
  }
  return kNoHit;
}

class LvbMargin : public ::testing::TestWithParam<double> {};

TEST_P(LvbMargin, BlockerWithinTheOriginOffsetOfALeafBoxKeepsTheBit) {
  const SliverScene s(GetParam());
  const KdTree tree = s.tree();
  const std::uint32_t receiver = leaf_holding_only(tree, 0), blocker = leaf_holding_only(tree, 1);
  ASSERT_NE(receiver, kNoHit);
  ASSERT_NE(blocker, kNoHit);
  const Aabbd box{Vec3d(tree.leaves()[receiver].tight.lo), Vec3d(tree.leaves()[receiver].tight.hi)};
  const Aabbd blocker_box{Vec3d(tree.leaves()[blocker].tight.lo), Vec3d(tree.leaves()[blocker].tight.hi)};

  // The case is what it claims: the renderer's shadow ray from the edge is blocked (exactly),
  // the unwidened shaft misses the blocker's box and the widened one does not.
  const std::optional<Ray> ray = testing::renderer_shadow_ray(s.edge_point, s.tris[0], s.light);
  ASSERT_TRUE(ray);
  const std::vector<testing::ExactHit> hits = testing::exact_all_hits(*ray, s.tris);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_EQ(hits[0].triangle, 1u);
  EXPECT_FALSE(Shaft(s.light, box, 0).may_intersect(blocker_box)) << "outside the shaft without the margin";
  EXPECT_TRUE(Shaft(s.light, box, lvb_margin(tree)).may_intersect(blocker_box));

  const std::vector<Vec3d> lights{s.light};
  for (LvbMethod method : {LvbMethod::kReference, LvbMethod::kHierarchical}) {
    const LvbResult r = compute_lvb(tree, lights, {LvbBounds::kTight, method});
    EXPECT_TRUE(r.table.bit(receiver, 0)) << "the margin must keep the receiver's shadow test";
    std::mt19937_64 rng(3);
    const testing::CulledPairCheck c = testing::check_culled_pairs(tree, lights, r.table, rng);
    EXPECT_EQ(c.failures, 0u) << c.report();
  }
  // The check sees the blocker: with the receiver's bit cleared by hand it fails.
  LvbTable cleared = compute_lvb(tree, lights, {LvbBounds::kTight, LvbMethod::kHierarchical}).table;
  cleared.set(receiver, 0, false);
  std::mt19937_64 rng(3);
  EXPECT_GT(testing::check_culled_pairs(tree, lights, cleared, rng).failures, 0u);
}

INSTANTIATE_TEST_SUITE_P(Scales, LvbMargin, ::testing::Values(1.0, 1e3, 1e6),
                         [](const auto& p) { return "k" + std::to_string(static_cast<long long>(p.param)); });

}  // namespace
}  // namespace lvbrt
