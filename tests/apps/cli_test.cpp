// End-to-end checks of the `lvbrt` executable: exit codes, stdout/stderr split, messages.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/cli_runner.h"

namespace {

using lvbrt::testing::CliRun;

CliRun lvbrt(const std::string& args) {
  EXPECT_NE(std::getenv("LVBRT_CLI"), nullptr) << "LVBRT_CLI is set by CTest";
  return lvbrt::testing::run_lvbrt(args);
}

TEST(Cli, HelpAndVersionSucceed) {
  const CliRun help = lvbrt("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("info"), std::string::npos);
  const CliRun sub_help = lvbrt("info --help");
  EXPECT_EQ(sub_help.status, 0);
  EXPECT_NE(sub_help.out.find("--json"), std::string::npos);
  const CliRun version = lvbrt("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.out.rfind("lvbrt ", 0), 0u);
}

TEST(Cli, UsageErrorsExitWithTwo) {
  for (const char* args : {"", "info", "info builtin:city --no-such-option", "frobnicate",
                           "info builtin:city --time abc", "info builtin:city --light 1,2",
                           "info builtin:city --from 1,2,x", "info builtin:city --fov 200"}) {
    SCOPED_TRACE(args);
    const CliRun r = lvbrt(args);
    EXPECT_EQ(r.status, 2);
    EXPECT_TRUE(r.out.empty());
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  }
  EXPECT_EQ(lvbrt("info builtin:city --light 1,2").err,
            "lvbrt: error: --light: expected x,y,z or x,y,z,r,g,b, got '1,2'\n");
}

TEST(Cli, BadSceneFileGivesOneLineWithFileAndLine) {
  const auto path = lvbrt::testing::test_data("bad/aff_unknown_command.aff").string();
  const CliRun r = lvbrt("info " + path);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, path + ":8: error: unknown command 'sphere'\n");
  const CliRun missing = lvbrt("info /no/such/scene.aff");
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err, "/no/such/scene.aff: error: no such file\n");
  const CliRun format = lvbrt("info scene.xyz");
  EXPECT_EQ(format.status, 2);
  EXPECT_NE(format.err.find("unknown scene format '.xyz'"), std::string::npos);
  const CliRun dir = lvbrt("info " + lvbrt::testing::test_data("bad").string() + "/.aff");
  EXPECT_EQ(dir.status, 2);
}

TEST(Cli, InfoJsonDescribesTheBuiltinCity) {
  const CliRun r = lvbrt("info builtin:city --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scene"], "builtin:city");
  EXPECT_GE(j["triangles"].get<int>(), 30000);
  EXPECT_LE(j["triangles"].get<int>(), 80000);
  EXPECT_EQ(j["lights"].size(), 6u);
  EXPECT_EQ(j["camera"]["width"], 1920);
  EXPECT_TRUE(j.contains("bounds") && j.contains("load_seconds"));
}

TEST(Cli, LightAndCameraOptionsApply) {
  const CliRun r = lvbrt("info builtin:cornell --json --light 1,2,3 --light 4,5,6,0.5,0.5,0.5 --width 320 --height 200 --fov 30");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["lights"].size(), 4u);  // cornell's 2 plus the two added
  EXPECT_EQ(j["lights"][3]["position"], nlohmann::json({4.0, 5.0, 6.0}));
  EXPECT_EQ(j["camera"]["width"], 320);
  EXPECT_EQ(j["camera"]["height"], 200);
  EXPECT_EQ(j["camera"]["fov_y_deg"], 30.0);
}

TEST(Cli, KitchenInfoAtATime) {
  LVBRT_REQUIRE_SCENE(path, "bart/kitchen/kitchen.aff");
  const CliRun r = lvbrt("info " + path.string() + " --time 5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["triangles_in_files"], 110561);
  EXPECT_EQ(j["zero_area_dropped"], 41);
  EXPECT_EQ(j["camera"]["animated"], true);
  EXPECT_NEAR(j["camera"]["from"][0].get<double>(), 3.5, 1e-9);
  // Warnings go to stderr, once per kind.
  EXPECT_NE(r.err.find("warning: zero-area triangles dropped (41 times)"), std::string::npos) << r.err;
}

}  // namespace
