// `lvbrt bench lvb`: the shadow-pass benchmark runs on the renderer's own shadow tests and
// reports consistent counts for every pass.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "support/cli_runner.h"

namespace {

using lvbrt::testing::CliRun;

TEST(BenchCli, LvbShadowPassCountsMatchTheRender) {
  LVBRT_REQUIRE_CLI();
  // The city with tight boxes culls some tests even at this size (cornell culls none).
  const std::string scene = "builtin:city --width 48 --height 36 --kd-preset paper";
  const CliRun bench = lvbrt::testing::run_lvbrt("bench lvb " + scene + " --lvb-bounds tight --repeats 1 --threads 2 --no-classes --json");
  ASSERT_EQ(bench.status, 0) << bench.err;
  const nlohmann::json b = nlohmann::json::parse(bench.out);
  const auto json_path = std::filesystem::path(::testing::TempDir()) / ("lvbrt_bench_" + std::to_string(::getpid()) + ".json");
  const auto png = std::filesystem::path(::testing::TempDir()) / ("lvbrt_bench_" + std::to_string(::getpid()) + ".png");
  const CliRun render = lvbrt::testing::run_lvbrt("render " + scene + " --max-depth 0 --lvb paper --lvb-bounds tight -o " +
                                                  png.string() + " --json " + json_path.string());
  ASSERT_EQ(render.status, 0) << render.err;
  const nlohmann::json r = nlohmann::json::parse(lvbrt::testing::read_text(json_path));
  std::filesystem::remove(json_path);
  std::filesystem::remove(png);

  // The benchmark's tests are the render's tests that face their light; its culls are the render's.
  std::uint64_t facing = 0, culled = 0;
  for (const auto& l : r["renders"][0]["shadow_per_light"])
    facing += l["tests"].get<std::uint64_t>() - l["skipped_facing_away"].get<std::uint64_t>();
  for (const auto& l : r["renders"][0]["lvb"]["per_light"]) culled += l["culled"].get<std::uint64_t>();
  const std::uint64_t tests = b["shadow_tests"];
  ASSERT_GT(tests, 0u);
  EXPECT_EQ(tests, facing);
  EXPECT_GT(culled, 0u);
  const nlohmann::json& p = b["passes"];
  ASSERT_EQ(p.size(), 7u);  // --no-classes: the LVB passes and the cache alone
  EXPECT_EQ(p[0]["rays_traced"].get<std::uint64_t>(), tests);               // off
  EXPECT_EQ(p[1]["rays_traced"].get<std::uint64_t>(), tests - culled);      // paper
  EXPECT_EQ(p[2]["rays_traced"], p[1]["rays_traced"]);                      // exact traces the same bit-1 rays
  EXPECT_EQ(p[3]["rays_traced"].get<std::uint64_t>(), tests);               // Embree, all
  EXPECT_EQ(p[4]["rays_traced"], p[1]["rays_traced"]);                      // Embree, bit 1
  EXPECT_NEAR(b["culled_share"].get<double>(), double(culled) / double(tests), 1e-12);
  EXPECT_LE(b["paper_wrong_culls"].get<std::uint64_t>(), culled);
  for (const auto& pass : p) EXPECT_GT(pass["seconds"].get<double>(), 0.0);
}

TEST(BenchCli, LvbClassesPassesTraceWhatTheClassesLeave) {
  LVBRT_REQUIRE_CLI();
  const CliRun bench = lvbrt::testing::run_lvbrt(
      "bench lvb builtin:cornell --width 48 --height 36 --repeats 1 --classes-depth 2 --json");
  ASSERT_EQ(bench.status, 0) << bench.err;
  const nlohmann::json b = nlohmann::json::parse(bench.out);
  const nlohmann::json& p = b["passes"];
  ASSERT_EQ(p.size(), 11u);
  const std::uint64_t tests = b["shadow_tests"];
  const double decided = b["classes"]["decided_share"];
  EXPECT_GT(decided, 0.0);
  EXPECT_EQ(p[5]["name"], "kd-tree, classes");
  EXPECT_EQ(p[6]["name"], "Embree, classes");
  EXPECT_EQ(p[5]["rays_traced"], p[6]["rays_traced"]);
  EXPECT_NEAR(double(p[5]["rays_traced"].get<std::uint64_t>()), double(tests) * (1 - decided), 0.5);
  EXPECT_EQ(b["classes"]["depth"], 2);
  EXPECT_GT(b["classes"]["memory_bytes"].get<double>(), 0);
}

TEST(BenchCli, LvbCachePassesAnswerAsTheFullRays) {
  LVBRT_REQUIRE_CLI();
  const CliRun bench = lvbrt::testing::run_lvbrt(
      // 96x72: the hits depend on which tests share a chunk (the recorded order is the tiles'
      // as the threads took them) and on the build's tree; at 48x36 an unoptimized build saw 0-2.
      "bench lvb builtin:cornell --width 96 --height 72 --repeats 2 --classes-depth 1 --cache-grid 4 --json");
  ASSERT_EQ(bench.status, 0) << bench.err;
  const nlohmann::json b = nlohmann::json::parse(bench.out);
  const nlohmann::json& p = b["passes"];
  ASSERT_EQ(p.size(), 11u);
  EXPECT_EQ(b["cache"]["grid"], 4);
  EXPECT_EQ(b["cache"]["cells_per_light"], 96);
  const std::uint64_t tests = b["shadow_tests"];
  const std::uint64_t class_traced = p[5]["rays_traced"];
  const char* names[] = {"kd-tree, cache", "Embree, cache", "kd-tree, classes+cache", "Embree, classes+cache"};
  for (int k = 0; k < 4; ++k) {
    const nlohmann::json& row = p[7 + k];
    SCOPED_TRACE(names[k]);
    EXPECT_EQ(row["name"], names[k]);
    const std::uint64_t hits = row["cache_hits"], traced = row["rays_traced"];
    EXPECT_GT(hits, 0u);
    // Rays left to the cache: all tests alone, the classes' TEST ones after them.
    EXPECT_EQ(traced + hits, k < 2 ? tests : class_traced);
    EXPECT_NEAR(row["cache_hit_share"].get<double>(), double(hits) / double(traced + hits), 1e-12);
    EXPECT_GT(row["speedup_over_embree_all"].get<double>(), 0.0);
    if (k % 2 == 0) EXPECT_EQ(row["answers_differing_from_lvb_off"], 0);  // the kd-tree rows are checked
  }
}

TEST(BenchCli, LvbRejectsBadOptions) {
  LVBRT_REQUIRE_CLI();
  for (const char* args : {"bench lvb builtin:cornell --lvb-bounds box", "bench lvb builtin:cornell --repeats 0",
                           "bench lvb builtin:cornell --kd-preset nope", "bench lvb builtin:cornell --cache-grid 65",
                           "bench lvb"}) {
    const CliRun r = lvbrt::testing::run_lvbrt(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.out, "") << args;
  }
}

}  // namespace
