// --lvb-test (issue 21): the study readings of the paper's "included in the frustum" are
// accepted by lvb, render and bench lvb, labelled unsafe in --help and in the JSON, and a
// render with the naive test on a scene where it errs reports its wrong culls per light.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "support/cli_runner.h"

namespace {

using lvbrt::testing::CliRun;
using lvbrt::testing::run_lvbrt;

const std::string kSmall = "builtin:cornell --width 32 --height 24";

TEST(LvbTestOptionCli, HelpLabelsTheStudyModesUnsafe) {
  LVBRT_REQUIRE_CLI();
  for (const char* cmd : {"lvb --help", "render --help", "bench lvb --help"}) {
    const CliRun r = run_lvbrt(cmd);
    ASSERT_EQ(r.status, 0) << cmd;
    EXPECT_NE(r.out.find("--lvb-test"), std::string::npos) << cmd;
    EXPECT_NE(r.out.find("NOT SAFE FOR RENDERING"), std::string::npos) << cmd;
  }
}

TEST(LvbTestOptionCli, AcceptedByLvbRenderAndBenchLvbAndLabelledInTheJson) {
  LVBRT_REQUIRE_CLI();
  const auto dir = lvbrt::testing::fresh_folder("lvb_test_option");
  const std::string png = lvbrt::testing::quoted_path(dir / "out.png");
  for (const std::string test : {"conservative", "naive", "all-corners", "centre"}) {
    SCOPED_TRACE(test);
    const bool safe = test == "conservative";
    const CliRun lvb = run_lvbrt("lvb " + kSmall + " --lvb-test " + test + " --json");
    ASSERT_EQ(lvb.status, 0) << lvb.err;
    const nlohmann::json l = nlohmann::json::parse(lvb.out);
    EXPECT_EQ(l["lvb_test"], test);
    EXPECT_EQ(l["safe_for_rendering"], safe);
    const CliRun text = run_lvbrt("lvb " + kSmall + " --lvb-test " + test);
    ASSERT_EQ(text.status, 0) << text.err;
    EXPECT_EQ(text.out.find("NOT safe for rendering") != std::string::npos, !safe) << text.out;

    const CliRun render = run_lvbrt("render " + kSmall + " --max-depth 0 --lvb paper --lvb-test " + test +
                                    " --lvb-verify -o " + png + " --json -");
    ASSERT_EQ(render.status, 0) << render.err;
    const nlohmann::json r = nlohmann::json::parse(render.out)["renders"][0]["lvb"];
    EXPECT_EQ(r["lvb_test"], test);
    EXPECT_EQ(r["safe_for_rendering"], safe);
    for (const auto& light : r["per_light"]) {
      EXPECT_TRUE(light.contains("wrong_culls"));
      EXPECT_TRUE(light.contains("wrong_share"));
    }

    const CliRun bench = run_lvbrt("bench lvb " + kSmall + " --lvb-test " + test + " --repeats 1 --no-classes --json");
    ASSERT_EQ(bench.status, 0) << bench.err;
    const nlohmann::json b = nlohmann::json::parse(bench.out);
    EXPECT_EQ(b["lvb_test"], test);
    EXPECT_EQ(b["safe_for_rendering"], safe);
    if (safe) {
      EXPECT_EQ(b["exact_wrong_culls"], 0);
    }
  }
  std::filesystem::remove_all(dir);
}

// Table 4's two denominators (issue 21): the paper's leaf counts include empty leaves, so
// `lvbrt lvb` gives the culled share of all leaves beside that of the non-empty ones.
TEST(LvbTestOptionCli, LvbReportsCulledLeavesOfAllAndOfNonEmptyLeaves) {
  LVBRT_REQUIRE_CLI();
  const std::string scene = lvbrt::testing::quoted_path(lvbrt::testing::test_data("good/plate_over_floor.aff"));
  const CliRun r = run_lvbrt("lvb " + scene + " --lvb-test naive --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const double all = j["leaves"], nonempty = j["nonempty_leaves"];
  ASSERT_LT(nonempty, all) << "the scene has empty leaves";
  const nlohmann::json& l = j["per_light"][0];
  const double culled = l["culled_leaves"];
  ASSERT_GT(culled, 0.0);
  EXPECT_DOUBLE_EQ(l["culled_of_all"].get<double>(), culled / all);
  EXPECT_DOUBLE_EQ(l["culled_of_nonempty"].get<double>(), culled / nonempty);
  const CliRun text = run_lvbrt("lvb " + scene + " --lvb-test naive");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("/nonempty"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("/all"), std::string::npos) << text.out;
}

TEST(LvbTestOptionCli, RefusedValuesAndCombinationsExitTwoWithOneLine) {
  LVBRT_REQUIRE_CLI();
  const auto dir = lvbrt::testing::fresh_folder("lvb_test_refused");
  const std::string png = " -o " + lvbrt::testing::quoted_path(dir / "out.png");
  const std::string saved = lvbrt::testing::quoted_path(dir / "bits.lvb");
  ASSERT_EQ(run_lvbrt("lvb " + kSmall + " --save " + saved).status, 0);
  for (const std::string& args :
       {"lvb " + kSmall + " --lvb-test included", "render " + kSmall + png + " --lvb paper --lvb-test included",
        "bench lvb " + kSmall + " --lvb-test included",
        // Study bits are never saved; where no bits are computed the option does nothing.
        "lvb " + kSmall + " --lvb-test naive --save " + lvbrt::testing::quoted_path(dir / "naive.lvb"),
        "render " + kSmall + png + " --lvb-test naive", "render " + kSmall + png + " --lvb classes --lvb-test naive",
        "render " + kSmall + png + " --lvb paper --lvb-file " + saved + " --lvb-test naive"}) {
    SCOPED_TRACE(args);
    const CliRun r = run_lvbrt(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_NE(r.err.find("--lvb-test"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "naive.lvb"));
  std::filesystem::remove_all(dir);
}

// The plate spans the shaft from the floor to the light with no corner inside it (and holds
// none of its vertices): the naive test culls the floor's tests in the plate's shadow, the
// conservative test keeps them, and --lvb-verify counts the naive test's wrong culls per light,
// in the text, the JSON and the debug picture's totals.
TEST(LvbTestOptionCli, TheNaiveTestErrsWhereAPlateSpansTheShaft) {
  LVBRT_REQUIRE_CLI();
  const auto dir = lvbrt::testing::fresh_folder("lvb_test_plate");
  const std::string scene = lvbrt::testing::quoted_path(lvbrt::testing::test_data("good/plate_over_floor.aff"));
  const auto run = [&](const std::string& test) {
    const CliRun r = run_lvbrt("render " + scene + " --max-depth 0 --lvb paper --lvb-bounds tight --lvb-test " + test +
                               " --lvb-verify --lvb-debug-light 0 -o " + lvbrt::testing::quoted_path(dir / (test + ".png")) +
                               " --json " + lvbrt::testing::quoted_path(dir / (test + ".json")));
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("Per light, culled / wrong of its tests: 0: "), std::string::npos) << r.out;
    return std::make_pair(r.out, nlohmann::json::parse(lvbrt::testing::read_text(dir / (test + ".json")))["renders"][0]);
  };
  const auto [naive_text, naive] = run("naive");
  const auto [safe_text, safe] = run("conservative");
  const nlohmann::json& n = naive["lvb"]["per_light"][0];
  const nlohmann::json& c = safe["lvb"]["per_light"][0];
  EXPECT_GT(n["wrong_culls"].get<std::uint64_t>(), 0u) << naive_text;
  EXPECT_GT(n["wrong_share"].get<double>(), 0.0);
  EXPECT_GT(n["culled"].get<std::uint64_t>(), c["culled"].get<std::uint64_t>());
  EXPECT_EQ(c["wrong_culls"], 0);
  EXPECT_GT(naive["lvb_debug"]["wrong_culls"].get<std::uint64_t>(), 0u);  // red in the picture
  EXPECT_EQ(safe["lvb_debug"]["wrong_culls"], 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "naive.lvb-light0.png"));
  EXPECT_NE(naive_text.find("NOT safe for rendering"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
