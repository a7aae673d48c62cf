// `lvbrt render --lvb classes`: culling with the per-triangle visibility classes on both
// engines, verified and compared with the render without culling, in the JSON and the summary.

#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "support/cli_runner.h"

namespace {

using lvbrt::testing::read_text;
using lvbrt::testing::run_lvbrt;

TEST(RenderClassesCli, BothEnginesDecideTestsWithoutWrongOnes) {
  const std::string dir = ::testing::TempDir();
  for (const std::string engine : {"kdtree", "embree"}) {
    const std::string json = dir + "classes_" + engine + ".json";
    const auto r = run_lvbrt("render builtin:cornell -o " + dir + "classes_" + engine + ".png --width 64 --height 48 --engine " +
                             engine + " --lvb classes --classes-depth 2 --lvb-verify --lvb-baseline --json " + json);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("Visibility classes (depth 2"), std::string::npos) << r.out;
    const nlohmann::json j = nlohmann::json::parse(read_text(json));
    const nlohmann::json& c = j["renders"][0]["classes"];
    ASSERT_TRUE(c.is_object()) << engine;
    EXPECT_EQ(c["depth"], 2);
    EXPECT_TRUE(c["identical_to_culling_off"].get<bool>()) << engine;
    std::uint64_t decided = 0;
    for (const auto& l : c["per_light"]) {
      EXPECT_EQ(l["wrong_lit"], 0) << engine;
      EXPECT_EQ(l["wrong_shadowed"], 0) << engine;
      EXPECT_EQ(l["tests"].get<std::uint64_t>(),
                l["decided_lit"].get<std::uint64_t>() + l["decided_shadowed"].get<std::uint64_t>() +
                    l["traced"].get<std::uint64_t>());
      decided += l["decided_lit"].get<std::uint64_t>() + l["decided_shadowed"].get<std::uint64_t>();
    }
    EXPECT_GT(decided, 0u) << engine;
  }
}

TEST(RenderClassesCli, OptionsThatDoNothingAreRefused) {
  const std::string out = " -o " + ::testing::TempDir() + "classes_refused.png --width 16 --height 12";
  EXPECT_EQ(run_lvbrt("render builtin:cornell" + out + " --classes-depth 2").status, 2);
  EXPECT_EQ(run_lvbrt("render builtin:cornell" + out + " --lvb classes --lvb-bounds cell").status, 2);
  EXPECT_EQ(run_lvbrt("render builtin:cornell" + out + " --lvb classes --classes-depth 13").status, 2);
}

}  // namespace
