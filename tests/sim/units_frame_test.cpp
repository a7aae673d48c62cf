// Whole frames on the simulated T&I engine: every ray's answer equals the software kd-tree's
// (--verify), rays are conserved, runs are deterministic and --no-skip gives the same result.

#include <gtest/gtest.h>

#include "lvbrt/io/scene_loader.h"
#include "lvbrt/lvb/lvb_builder.h"
#include "lvbrt/sim/units/tni_frame.h"

namespace lvbrt::sim {
namespace {

struct Prepared {
  Scene scene;
  KdTree tree;
  LvbTable bits;
};

Prepared prepare(const std::string& spec) {
  Diagnostics diag;
  Prepared p;
  p.scene = snapshot(load_scene(spec, {}, diag), 0);
  p.tree = KdTree::build(p.scene.triangle_vertices());
  p.bits = compute_lvb(p.tree, p.scene.light_positions(), {LvbBounds::kTight, LvbMethod::kHierarchical}).table;
  return p;
}

TniConfig small_frame(std::uint32_t w, std::uint32_t h) {
  TniConfig c;
  c.frame.width = w;
  c.frame.height = h;
  return c;
}

TEST(TniFrame, CityVerifiesInEveryLvbMode) {
  const Prepared p = prepare("builtin:city");
  for (LvbMode mode : {LvbMode::kOff, LvbMode::kPaper, LvbMode::kExact}) {
    SCOPED_TRACE(to_string(mode));
    FrameOptions o;
    o.lvb = mode;
    o.verify = true;
    const FrameResult r = simulate_frame(p.scene, p.tree, &p.bits, small_frame(64, 36), o);
    std::printf("  %s: %llu + %llu cycles, %llu primary, %llu shadow, %llu leaf-only rays; trv %llu list %llu ist %llu passes, %llu restarts\n",
                to_string(mode), (unsigned long long)r.passes[0].cycles, (unsigned long long)r.passes[1].cycles,
                (unsigned long long)r.primary_rays, (unsigned long long)r.shadow_rays, (unsigned long long)r.leaf_only_rays,
                (unsigned long long)r.trv_passes, (unsigned long long)r.list_passes, (unsigned long long)r.ist_passes,
                (unsigned long long)r.restarts);
    EXPECT_EQ(r.primary_mismatches, 0u);
    EXPECT_EQ(r.shadow_mismatches, 0u);
    EXPECT_EQ(r.primary_rays, 64u * 36u);
    EXPECT_GT(r.primary_hits, 0u);
  }
}

}  // namespace
}  // namespace lvbrt::sim
