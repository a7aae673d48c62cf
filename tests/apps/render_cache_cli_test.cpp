// `lvbrt render --lvb cache` and `--lvb classes+cache`: the shadow cache alone and after the
// visibility classes on both engines, verified and compared with the render without culling,
// in the JSON and the summary.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/cli_runner.h"

namespace {

using lvbrt::testing::read_text;
using lvbrt::testing::run_lvbrt;

TEST(RenderCacheCli, BothModesOnBothEnginesAnswerWithoutWrongOnes) {
  LVBRT_REQUIRE_CLI();
  const std::string dir = ::testing::TempDir();
  for (const std::string mode : {"cache", "classes+cache"})
    for (const std::string engine : {"kdtree", "embree"}) {
      SCOPED_TRACE(mode + " on " + engine);
      const std::string name = dir + "cache_" + (mode == "cache" ? "alone" : "classes") + "_" + engine;
      const auto r = run_lvbrt("render builtin:cornell -o " + name + ".png --width 64 --height 48 --engine " + engine +
                               " --lvb " + mode + " --cache-grid 4" +
                               (mode == "cache" ? "" : " --classes-depth 1") + " --lvb-verify --lvb-baseline --json " +
                               name + ".json");
      ASSERT_EQ(r.status, 0) << r.err;
      EXPECT_NE(r.out.find("Shadow cache (grid 4, 96 cells per light)"), std::string::npos) << r.out;
      EXPECT_NE(r.out.find("answered by a cached occluder"), std::string::npos) << r.out;
      EXPECT_NE(r.out.find("0 wrong decisions"), std::string::npos) << r.out;
      EXPECT_EQ(r.out.find("Visibility classes") != std::string::npos, mode == "classes+cache") << r.out;
      const nlohmann::json j = nlohmann::json::parse(read_text(name + ".json"));
      const nlohmann::json& render = j["renders"][0];
      const nlohmann::json& c = render["cache"];
      ASSERT_TRUE(c.is_object());
      EXPECT_EQ(render["classes"].is_object(), mode == "classes+cache");
      EXPECT_EQ(c["grid"], 4);
      EXPECT_EQ(c["cells_per_light"], 96);
      EXPECT_TRUE(c["verified"].get<bool>());
      EXPECT_TRUE(c["identical_to_culling_off"].get<bool>());
      std::uint64_t hits = 0, traced = 0;
      for (const auto& l : c["per_light"]) {
        EXPECT_EQ(l["wrong_cache_hits"], 0);
        EXPECT_EQ(l["wrong"], 0);
        EXPECT_EQ(l["tests"].get<std::uint64_t>(), l["decided_lit"].get<std::uint64_t>() +
                                                        l["decided_shadowed"].get<std::uint64_t>() +
                                                        l["cache_hits"].get<std::uint64_t>() + l["traced"].get<std::uint64_t>());
        if (mode == "cache") {
          EXPECT_EQ(l["decided_lit"], 0);
        }
        hits += l["cache_hits"].get<std::uint64_t>();
        traced += l["traced"].get<std::uint64_t>();
        EXPECT_GE(l["oracle_unoccluded"].get<double>(), 0.0);
      }
      EXPECT_GT(hits, 0u);
      // The renderer's own counters agree: shadow rays are the traced ones only.
      std::uint64_t stat_hits = 0;
      for (const auto& l : render["shadow_per_light"]) stat_hits += l["cache_hits"].get<std::uint64_t>();
      EXPECT_EQ(stat_hits, hits);
      EXPECT_EQ(render["rays"]["shadow"].get<std::uint64_t>(), traced);
    }
}

TEST(RenderCacheCli, LastOccluderOnlyIsOneCellPerLight) {
  LVBRT_REQUIRE_CLI();
  const auto r = run_lvbrt("render builtin:cornell -o " + ::testing::TempDir() + "cache_last.png --width 32 --height 24 "
                           "--lvb cache --cache-grid 0 --json -");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["renders"][0]["cache"]["cells_per_light"], 1);
  EXPECT_FALSE(j["renders"][0]["cache"]["verified"].get<bool>());
}

TEST(RenderCacheCli, OptionsThatDoNothingAreRefused) {
  LVBRT_REQUIRE_CLI();
  const std::string out = " -o " + ::testing::TempDir() + "cache_refused.png --width 16 --height 12";
  for (const std::string args : {" --cache-grid 4", " --lvb classes --cache-grid 4", " --lvb cache --cache-grid 65",
                                 " --lvb cache --cache-grid -1", " --lvb cache --lvb-bounds cell",
                                 " --lvb cache --classes-depth 2", " --lvb classes+cache --lvb-file x.lvb",
                                 " --lvb cache --engine embree --kd-preset paper", " --lvb cachee"}) {
    const auto r = run_lvbrt("render builtin:cornell" + out + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.out, "") << args;
  }
  // With --lvb-verify the kd-tree checks Embree's render, so its options count.
  EXPECT_EQ(run_lvbrt("render builtin:cornell" + out + " --lvb cache --engine embree --lvb-verify --kd-preset paper").status, 0);
}

}  // namespace
