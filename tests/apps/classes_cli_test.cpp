// `lvbrt classes`: the per-light class shares in JSON, the view's decided share and ceiling,
// bad options refused, and the CLI's conventions (issue 23): progress lines with the time
// left, -q, plurals.

#include <gtest/gtest.h>

#include <regex>

#include <nlohmann/json.hpp>

#include "support/cli_runner.h"

namespace lvbrt {
namespace {

using testing::run_lvbrt;

TEST(ClassesCli, JsonSharesPerLight) {
  LVBRT_REQUIRE_CLI();
  const auto r = run_lvbrt("classes builtin:cornell --depth 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["per_light"].size(), j["lights"].get<std::size_t>());
  ASSERT_GE(j["lights"].get<int>(), 1);
  EXPECT_EQ(j["max_depth"], 1);
  double lit = 0;
  for (const auto& l : j["per_light"]) {
    const double sum = l["area_lit"].get<double>() + l["area_shadowed"].get<double>() + l["area_test"].get<double>();
    EXPECT_NEAR(sum, 1.0, 1e-9);
    lit += l["area_lit"].get<double>();
  }
  EXPECT_GT(lit, 0) << "the cornell box has lit parts";
  EXPECT_GT(j["memory_bytes"].get<double>(), 0);
}

TEST(ClassesCli, CeilingOnTheViewsPrimaryTests) {
  LVBRT_REQUIRE_CLI();
  const auto r = run_lvbrt("classes builtin:cornell --depth 2 --width 96 --height 96 --ceiling --ceiling-grid 4 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["view"]["width"], 96);
  EXPECT_EQ(j["view"]["ceiling_grid"], 4);
  std::uint64_t tests = 0;
  for (const auto& l : j["per_light"]) {
    const auto& v = l["view"];
    tests += v["tests"].get<std::uint64_t>();
    EXPECT_LE(v["decided_lit"].get<std::uint64_t>(), v["ceiling_lit"].get<std::uint64_t>());
    EXPECT_LE(v["decided_shadowed"].get<std::uint64_t>(), v["ceiling_shadowed"].get<std::uint64_t>());
    EXPECT_LE(v["ceiling_share"].get<double>(), 1.0);
    EXPECT_GT(v["decided_share"].get<double>(), 0.0);
    EXPECT_LE(v["ceiling_rays"].get<std::uint64_t>(), 15 * v["ceiling_parts"].get<std::uint64_t>()) << "15 rays a part";
  }
  EXPECT_EQ(j["view"]["tests"].get<std::uint64_t>(), tests);
  EXPECT_GT(tests, 96u * 96 / 2) << "most pixels see a lit side of the box";
  const auto text = run_lvbrt("classes builtin:cornell --depth 1 --width 32 --height 32 --ceiling");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("ceiling"), std::string::npos) << text.out;
  const auto alone = run_lvbrt("classes builtin:cornell --ceiling-grid 3");
  EXPECT_EQ(alone.status, 2);
  EXPECT_NE(alone.err.find("--ceiling-grid: only with --ceiling"), std::string::npos) << alone.err;
  EXPECT_EQ(run_lvbrt("classes builtin:cornell --ceiling --ceiling-grid 0").status, 2);
}

TEST(ClassesCli, RejectsBadOptions) {
  LVBRT_REQUIRE_CLI();
  EXPECT_EQ(run_lvbrt("classes builtin:cornell --depth 13").status, 2);
  EXPECT_EQ(run_lvbrt("classes builtin:cornell --depth -1").status, 2);
  EXPECT_EQ(run_lvbrt("classes builtin:cornell --max-memory 0").status, 2);
  EXPECT_EQ(run_lvbrt("classes /nonexistent.aff").status, 2);
  struct Case {
    const char* args;
    const char* message;
  };
  for (const Case& c : {Case{"classes builtin:cornell --max-memory nan", "lvbrt: error: --max-memory: non-finite number 'nan'"},
                        Case{"classes builtin:cornell --depth 0 --min-edge 0.5",
                             "lvbrt: error: --min-edge: parts are split only with --depth 1 or more\n"},
                        Case{"classes builtin:cornell --detail 1", "lvbrt: error: --detail: only AFF scenes"}}) {
    const auto r = run_lvbrt(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_EQ(r.err.find(c.message), 0u) << c.args << "\n" << r.err;
  }
}

TEST(ClassesCli, ProgressLinesPluralsAndQuiet) {
  LVBRT_REQUIRE_CLI();
  // The cornell box's triangles come in several chunks of 256, each reported.
  const auto r = testing::run_shell("LVBRT_PROGRESS_INTERVAL=0 \"$LVBRT\" classes builtin:cornell --depth 1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(R"(^classes: \d+% \(\d+ of \d+\))"))) << r.err;
  EXPECT_NE(r.err.find(" left\n"), std::string::npos) << "an estimate of the time left: " << r.err;
  EXPECT_NE(r.out.find(" triangles, 2 lights; depth limit 1\n"), std::string::npos) << r.out;
  const auto quiet = testing::run_shell("LVBRT_PROGRESS_INTERVAL=0 \"$LVBRT\" classes builtin:cornell --depth 1 -q");
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  const auto table = [](const std::string& out) { return out.substr(0, out.find("preprocess")); };  // not the time
  EXPECT_EQ(table(quiet.out), table(r.out)) << "-q keeps the results";
}

}  // namespace
}  // namespace lvbrt
