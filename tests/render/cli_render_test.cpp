// `lvbrt render` end to end: PNG and JSON written, summary on stdout only, usage errors exit 2.
// Needs LVBRT_CLI (set by CTest); skipped when the binary is run by hand without it.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "lvbrt/io/image_reader.h"

#include "support/cli_runner.h"

namespace {

using lvbrt::testing::CliRun;
using lvbrt::testing::read_text;

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::path(::testing::TempDir()) / ("lvbrt_render_" + std::to_string(::getpid()) + "_" + name);
}

CliRun lvbrt(const std::string& args) { return lvbrt::testing::run_lvbrt(args); }


TEST(RenderCli, WritesPngJsonAndSummary) {
  LVBRT_REQUIRE_CLI();
  const auto png = temp("cornell.png"), json = temp("cornell.json");
  const CliRun r = lvbrt("render builtin:cornell -o " + png.string() + " --width 40 --height 30 --spp 4 --max-depth 3 --threads 2 --json " +
                         json.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");  // not a terminal: no progress bar, and builtins have no warnings
  EXPECT_NE(r.out.find("Rendered builtin:cornell at 40x30"), std::string::npos) << r.out;
  const lvbrt::Texture image = lvbrt::read_texture(png, "out");
  EXPECT_EQ(image.width, 40);
  EXPECT_EQ(image.height, 30);
  const nlohmann::json j = nlohmann::json::parse(read_text(json));
  EXPECT_EQ(j["spp"], 4);
  EXPECT_EQ(j["threads"], 2);
  const nlohmann::json& run = j["renders"][0];
  EXPECT_EQ(run["engine"], "kdtree");
  EXPECT_EQ(run["rays"]["primary"], 40 * 30 * 4);
  EXPECT_GT(run["rays"]["reflection"].get<int>(), 0);
  EXPECT_GT(run["rays"]["refraction"].get<int>(), 0);
  EXPECT_EQ(run["shadow_per_light"].size(), j["lights"].get<std::size_t>());
  std::uint64_t traced = 0, tests = 0;
  for (const auto& l : run["shadow_per_light"]) {
    traced += l["traced"].get<std::uint64_t>();
    tests += l["tests"].get<std::uint64_t>();
    EXPECT_EQ(l["tests"].get<std::uint64_t>(), l["traced"].get<std::uint64_t>() + l["skipped_facing_away"].get<std::uint64_t>());
  }
  EXPECT_EQ(run["rays"]["shadow"].get<std::uint64_t>(), traced);
  EXPECT_EQ(run["shadow_tests"].get<std::uint64_t>(), tests);
  for (const char* k : {"primary", "secondary", "shadow", "shading"}) EXPECT_GE(run["thread_seconds"][k].get<double>(), 0.0);
  EXPECT_GT(run["mrays_per_second"].get<double>(), 0.0);
  std::filesystem::remove(png);
  std::filesystem::remove(json);
}

TEST(RenderCli, BothEnginesCompare) {
  LVBRT_REQUIRE_CLI();
  const auto png = temp("cornell2.png"), json = temp("cornell2.json");
  const CliRun r = lvbrt("render builtin:cornell -o " + png.string() + " --width 32 --height 18 --engine both --json " + json.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto embree_png = temp("cornell2.embree.png");
  EXPECT_TRUE(std::filesystem::exists(embree_png));
  const nlohmann::json j = nlohmann::json::parse(read_text(json));
  ASSERT_EQ(j["renders"].size(), 2u);
  EXPECT_EQ(j["renders"][1]["engine"], "embree");
  EXPECT_TRUE(j["comparison"].contains("time_ratio_kdtree_over_embree"));
  EXPECT_NE(r.out.find("kdtree / embree time"), std::string::npos);
  std::filesystem::remove(png);
  std::filesystem::remove(embree_png);
  std::filesystem::remove(json);
}

TEST(RenderCli, LvbDebugLightWritesTheTintedPicture) {
  LVBRT_REQUIRE_CLI();
  const auto png = temp("city_dbg.png"), json = temp("city_dbg.json");
  const auto picture = temp("city_dbg.lvb-light1.png");
  const CliRun r = lvbrt("render builtin:city -o " + png.string() + " --width 64 --height 36 --max-depth 0 --kd-preset paper --lvb exact " +
                         "--lvb-bounds tight --lvb-debug-light 1 --json " + json.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const lvbrt::Texture image = lvbrt::read_texture(picture, "out");
  EXPECT_EQ(image.width, 64);
  EXPECT_EQ(image.height, 36);
  const nlohmann::json j = nlohmann::json::parse(read_text(json));
  const nlohmann::json& d = j["renders"][0]["lvb_debug"];
  EXPECT_EQ(d["light"], 1);
  EXPECT_EQ(d["image"], picture.string());
  EXPECT_EQ(d["wrong_culls"], 0);  // exact mode
  // With primary rays only, the map's tests are all of the light's tests.
  EXPECT_EQ(d["primary_tests"], j["renders"][0]["shadow_per_light"][1]["tests"]);
  EXPECT_EQ(d["culled"], j["renders"][0]["lvb"]["per_light"][1]["culled"]);
  EXPECT_NE(r.out.find("Light 1 at primary hits"), std::string::npos) << r.out;
  for (const auto& p : {png, json, picture}) std::filesystem::remove(p);
}

TEST(RenderCli, UsageErrorsExitTwo) {
  LVBRT_REQUIRE_CLI();
  const auto png = temp("x.png"), file = temp("a_file");
  std::ofstream(file) << "not a folder";
  for (const std::string& args : {"render builtin:city -o " + png.string() + " --engine optix",
                                  "render builtin:city -o " + png.string() + " --spp 0",
                                  "render builtin:city -o " + png.string() + " --max-depth -1",
                                  "render builtin:city -o " + (file / "x.png").string() + " --width 8 --height 8",
                                  "render builtin:city -o " + png.string() + " --kd-preset nope",
                                  "render builtin:city -o " + png.string() + " --width 8 --height 8 --lvb-debug-light 99",
                                  "render builtin:city -o " + png.string() + " --engine embree --lvb-debug-light 0",
                                  "render builtin:city -o " + png.string() + " --lvb-debug-image y.png",
                                  std::string("render builtin:city")}) {
    const CliRun r = lvbrt(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << args;
    EXPECT_EQ(r.out, "") << args;
  }
  std::filesystem::remove(png);
  std::filesystem::remove(file);
}

}  // namespace
