// `lvbrt render` end to end: PNG and JSON written, summary on stdout only, usage errors exit 2.
// Needs LVBRT_CLI (set by CTest); skipped when the binary is run by hand without it.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <thread>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "lvbrt/base/host_memory.h"
#include "lvbrt/io/image_reader.h"

#include "support/cli_runner.h"

namespace {

using lvbrt::testing::CliRun;
using lvbrt::testing::quoted_path;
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

// --- Outputs (issue 23): checked, complete or absent, declared before the work. -------------

namespace {

using lvbrt::testing::folder_names;
using lvbrt::testing::fresh_folder;
using lvbrt::testing::run_shell;

TEST(RenderOutputs, AFullDiskFailsTheRunAndLeavesNoFile) {
  LVBRT_REQUIRE_CLI();
  // RLIMIT_FSIZE (ulimit -f, 1 KiB blocks) stands in for a full disk: writes past 4 KiB fail
  // (the PNG is about 17 KiB).
  const auto dir = fresh_folder("render_full");
  const CliRun r = run_shell("cd " + quoted_path(dir) + " && trap '' XFSZ && ulimit -f 4 && \"$LVBRT\" render builtin:city "
                             "-o big.png --width 160 --height 90 --json big.json -q");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.err, "lvbrt: error: cannot write 'big.png': File too large\n");
  EXPECT_EQ(r.out.find("Wrote"), std::string::npos) << r.out;
  EXPECT_TRUE(folder_names(dir).empty()) << "no PNG, no JSON, no temporary file";
}

TEST(RenderOutputs, FailedRunsLeaveNoFileAndKeepTheOldOne) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("render_failed");
  std::ofstream(dir / "bogus.lvb") << "not an LVB file";
  std::ofstream(dir / "kept.png") << "old";
  const std::string out = " -o " + quoted_path(dir / "out.png");
  for (const std::string& args : {"render /no/such/scene.aff" + out, "render builtin:cornell --lvb paper --lvb-file " +
                                                                         quoted_path(dir / "bogus.lvb") + out,
                                  "render /no/such/scene.aff -o " + quoted_path(dir / "kept.png")}) {
    const CliRun r = lvbrt(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
  }
  EXPECT_EQ(folder_names(dir), (std::vector<std::string>{"bogus.lvb", "kept.png"}));
  EXPECT_EQ(read_text(dir / "kept.png"), "old");
}

TEST(RenderOutputs, AFrameTooLargeForMemoryIsRefusedWithTheEstimate) {
  LVBRT_REQUIRE_CLI();
  const auto available = lvbrt::available_memory_bytes();
  if (available && *available > (std::uint64_t{200} << 30)) GTEST_SKIP() << "this machine could render the frame";
  const auto dir = fresh_folder("render_huge");
  const CliRun r = lvbrt("render builtin:city --width 65536 --height 65536 -o " + quoted_path(dir / "huge.png"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("a 65536x65536 frame needs about "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("of memory available"), std::string::npos) << r.err;
  EXPECT_TRUE(folder_names(dir).empty());
}

TEST(RenderOutputs, InterruptRemovesTheTemporaryFilesAndExits130) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("render_sigint");
  std::ofstream(dir / "frame.png") << "old";
  const std::string cli = std::getenv("LVBRT_CLI");
  const std::string png = (dir / "frame.png").string(), json = (dir / "frame.json").string();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::freopen("/dev/null", "w", stdout);
    ::freopen("/dev/null", "w", stderr);
    ::execl(cli.c_str(), cli.c_str(), "render", "builtin:city", "--width", "3000", "--height", "3000", "--threads", "1",
            "-o", png.c_str(), "--json", json.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // The temporary files exist from the start; interrupt once they are there.
  for (int i = 0; i < 200 && folder_names(dir).size() < 3; ++i) ::usleep(20000);
  EXPECT_EQ(folder_names(dir).size(), 3u) << "frame.png and two temporary files";
  ::kill(child, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal instead of stopping cleanly";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_EQ(folder_names(dir), std::vector<std::string>{"frame.png"});
  EXPECT_EQ(read_text(dir / "frame.png"), "old");
}

TEST(RenderOutputs, OutputsAreCheckedBeforeTheRender) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("render_precheck");
  const auto started = std::chrono::steady_clock::now();
  // A render of several seconds whose JSON cannot be written fails at once.
  const CliRun r = lvbrt("render builtin:city -o " + quoted_path(dir / "a.png") +
                         " --width 3000 --height 3000 --threads 1 --json /nonexistent/a.json");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "lvbrt: error: --json: cannot write '/nonexistent/a.json': no such folder '/nonexistent'\n");
  EXPECT_LT(seconds, 5.0) << "refused only after rendering";
  EXPECT_TRUE(folder_names(dir).empty());
}

TEST(RenderOutputs, MissingFoldersAreRefusedForEveryOutput) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("render_nofolder");
  const CliRun r = lvbrt("render builtin:cornell --width 8 --height 8 -o " + quoted_path(dir / "new" / "sub" / "a.png"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("-o: cannot write '" + (dir / "new" / "sub" / "a.png").string() + "': no such folder"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "new")) << "-o created the folder";
}

TEST(RenderOutputs, TwoOutputsNamingOneFileAreRefused) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("render_same");
  const std::string a = quoted_path(dir / "a.png");
  struct Case {
    std::string args, message;
  };
  for (const Case& c : {Case{"-o " + a + " --json " + a, "--json: '" + (dir / "a.png").string() + "' is also the output of -o"},
                        Case{"-o " + a + " --json " + quoted_path(dir / "." / "a.png"), "is also the output of -o"},
                        Case{"-o " + a + " --engine both --json " + quoted_path(dir / "a.embree.png"),
                             "is also the output of -o (Embree's image)"},
                        Case{"-o - --json -", "only one output can go to standard output"}}) {
    const CliRun r = lvbrt("render builtin:cornell --width 8 --height 8 " + c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
  }
  EXPECT_TRUE(folder_names(dir).empty());
}

TEST(RenderOutputs, DashIsStandardOutput) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("render_dash");
  const CliRun png = run_shell("cd " + quoted_path(dir) + " && \"$LVBRT\" render builtin:cornell --width 16 --height 8 -o -");
  ASSERT_EQ(png.status, 0) << png.err;
  EXPECT_EQ(png.out.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_NE(png.err.find("Wrote the image to standard output"), std::string::npos) << "the summary moves to stderr";
  const CliRun json = run_shell("cd " + quoted_path(dir) + " && \"$LVBRT\" render builtin:cornell --width 16 --height 8 -o a.png --json -");
  ASSERT_EQ(json.status, 0) << json.err;
  EXPECT_EQ(nlohmann::json::parse(json.out)["renders"][0]["output"], "a.png");
  EXPECT_EQ(folder_names(dir), std::vector<std::string>{"a.png"}) << "no file named '-'";
  const CliRun full = run_shell("\"$LVBRT\" render builtin:cornell --width 16 --height 8 -o - >/dev/full");
  EXPECT_EQ(full.status, 1);
  EXPECT_EQ(full.err, "lvbrt: error: cannot write to standard output: No space left on device\n");
}

TEST(RenderOutputs, TheExtensionSelectsTheFormat) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("render_formats");
  for (const char* name : {"a.exr", "a.pfm", "a.PNG"}) {
    const CliRun r = lvbrt("render builtin:cornell --width 16 --height 8 -o " + quoted_path(dir / name));
    ASSERT_EQ(r.status, 0) << name << r.err;
  }
  EXPECT_EQ(read_text(dir / "a.exr").substr(0, 4), std::string("\x76\x2f\x31\x01", 4));
  EXPECT_EQ(read_text(dir / "a.pfm").substr(0, 9), "PF\n16 8\n-");
  EXPECT_EQ(read_text(dir / "a.PNG").substr(1, 3), "PNG");
  const CliRun jpg = lvbrt("render builtin:cornell --width 16 --height 8 -o " + quoted_path(dir / "a.jpg"));
  EXPECT_EQ(jpg.status, 2);
  EXPECT_NE(jpg.err.find("unknown image format '.jpg' (supported: .png, .exr, .pfm)"), std::string::npos) << jpg.err;
  for (const std::string& args : {" -o " + quoted_path(dir / "b.exr") + " --exposure 1",
                                  " -o " + quoted_path(dir / "b.png") + " --exr-pixel float"}) {
    const CliRun r = lvbrt("render builtin:cornell --width 16 --height 8" + args);
    EXPECT_EQ(r.status, 2) << args;
  }
}

TEST(RenderOutputs, ExposureBrightensThePng) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("render_exposure");
  for (const char* ev : {"0", "1.5"}) {
    const CliRun r = lvbrt("render builtin:cornell --width 32 --height 32 --exposure " + std::string(ev) + " -o " +
                           quoted_path(dir / (std::string(ev) + ".png")));
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const lvbrt::Texture plain = lvbrt::read_texture(dir / "0.png", "0"), bright = lvbrt::read_texture(dir / "1.5.png", "1.5");
  ASSERT_EQ(plain.rgb.size(), bright.rgb.size());
  std::size_t brighter = 0;
  for (std::size_t i = 0; i < plain.rgb.size(); ++i) {
    EXPECT_GE(bright.rgb[i], plain.rgb[i]);
    brighter += bright.rgb[i] > plain.rgb[i];
  }
  EXPECT_GT(brighter, plain.rgb.size() / 2);
}

// --- Options (issue 23) ---------------------------------------------------------------------

TEST(RenderOptions, ThreadsAreUsedAsGiven) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("render_threads");
  const int n = static_cast<int>(std::thread::hardware_concurrency()) + 1;  // more than the cores
  const CliRun r = lvbrt("render builtin:cornell --width 32 --height 32 --threads " + std::to_string(n) + " -o " +
                         quoted_path(dir / "a.png") + " --json " + quoted_path(dir / "a.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_text(dir / "a.json"));
  EXPECT_EQ(j["threads"], n);
  EXPECT_EQ(j["renders"][0]["threads"], n);
  EXPECT_NE(r.out.find("on " + std::to_string(n) + " threads"), std::string::npos) << r.out;
  const CliRun one = lvbrt("render builtin:cornell --width 8 --height 8 --threads 1 -o " + quoted_path(dir / "b.png"));
  EXPECT_NE(one.out.find("on 1 thread in"), std::string::npos) << one.out;
}

TEST(RenderOptions, OptionsThatWouldDoNothingAreRefused) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("render_noop");
  const std::string out = " -o " + quoted_path(dir / "a.png");
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"--lvb-verify", "--lvb-verify: only with --lvb paper, exact, classes, cache or classes+cache"},
      {"--lvb-baseline", "--lvb-baseline: only with --lvb paper, exact, classes, cache or classes+cache"},
      {"--lvb-bounds cell", "--lvb-bounds: only with --lvb paper or exact"},
      {"--lvb-debug-light 0", "--lvb-debug-light: only with --lvb paper, exact, classes, cache or classes+cache"},
      {"--cache-grid 4", "--cache-grid: only with --lvb cache or classes+cache"},
      {"--lvb cache --lvb-bounds cell", "--lvb-bounds: not with --lvb cache (no leaf bits)"},
      {"--lvb cache --engine embree --kd-preset paper", "--kd-preset: Embree builds its own BVH (--engine embree)"},
      {"--lvb paper --lvb-file x.lvb --kd-preset paper", "--kd-preset: the kd-tree comes from --lvb-file"},
      {"--lvb paper --lvb-file x.lvb --lvb-bounds cell", "--lvb-bounds: the bits' bounds come from --lvb-file"},
      {"--engine embree --kd-leaf-triangles 4", "--kd-leaf-triangles: Embree builds its own BVH (--engine embree)"},
  };
  for (const Case& c : cases) {
    const CliRun r = lvbrt("render builtin:cornell --width 8 --height 8 " + c.args + out);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_EQ(r.err, "lvbrt: error: " + c.message + "\n") << c.args;
  }
  const std::string obj = lvbrt::testing::test_data("good/obj/two_materials.obj").string();
  const CliRun tess = lvbrt("info " + obj + " --tessellation 8");
  EXPECT_EQ(tess.status, 2);
  EXPECT_EQ(tess.err, "lvbrt: error: --tessellation: OBJ files have no spheres or cones to tessellate\n");
  EXPECT_TRUE(folder_names(dir).empty());
}

TEST(RenderOptions, EveryLvbCommandDefaultsToTheSameBounds) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("render_bounds");
  const std::string scene = "builtin:cornell --width 16 --height 16";
  const CliRun render = lvbrt("render " + scene + " --lvb paper -o " + quoted_path(dir / "a.png") + " --json -");
  const CliRun lvb = lvbrt("lvb " + scene + " --json");
  const CliRun bench = lvbrt("bench lvb " + scene + " --repeats 1 --json");
  const CliRun sim = lvbrt("sim " + scene + " --lvb paper --json -");
  ASSERT_EQ(render.status + lvb.status + bench.status + sim.status, 0) << render.err << lvb.err << bench.err << sim.err;
  const std::string bounds = nlohmann::json::parse(render.out)["renders"][0]["lvb"]["bounds"];
  EXPECT_EQ(nlohmann::json::parse(lvb.out)["bounds"], bounds);
  EXPECT_EQ(nlohmann::json::parse(bench.out)["lvb_bounds"], bounds);
  EXPECT_EQ(nlohmann::json::parse(sim.out)["lvb"]["bounds"], bounds);
  EXPECT_EQ(bounds, "tight");
}

TEST(RenderSummary, SaysWhatCullingDid) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("render_lvb_summary");
  const CliRun r = lvbrt("render builtin:city --width 96 --height 54 --lvb paper --lvb-verify --lvb-baseline -o " +
                         quoted_path(dir / "a.png") + " --json " + quoted_path(dir / "a.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_text(dir / "a.json"));
  std::uint64_t culled = 0, wrong = 0;
  for (const auto& l : j["renders"][0]["lvb"]["per_light"]) {
    culled += l["culled"].get<std::uint64_t>();
    wrong += l["wrong_culls"].get<std::uint64_t>();
  }
  const std::uint64_t tests = j["renders"][0]["shadow_tests"];
  ASSERT_GT(culled, 0u) << "tight bounds cull some of the city's tests";
  const auto grouped = [](std::uint64_t n) {
    std::string d = std::to_string(n), out;
    for (std::size_t i = 0; i < d.size(); ++i) out += (i > 0 && (d.size() - i) % 3 == 0 ? "," : "") + std::string(1, d[i]);
    return out;
  };
  EXPECT_NE(r.out.find("LVB (paper mode, tight bounds): " + grouped(culled) + " of " + grouped(tests) +
                       " shadow tests"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("decided without a ray; " + std::to_string(wrong) + " wrong decision"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" without LVB (image identical)."), std::string::npos) << r.out;
}

TEST(RenderProgress, LinesWithoutATerminalAndNoneWhenQuiet) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("render_progress");
  const std::string render = "\"$LVBRT\" render builtin:city --width 160 --height 90 --threads 1 -o " + quoted_path(dir / "a.png");
  const CliRun r = run_shell("LVBRT_PROGRESS_INTERVAL=0.02 " + render);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("render kdtree: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" left\n"), std::string::npos) << "an estimate of the time left: " << r.err;
  const CliRun quiet = run_shell("LVBRT_PROGRESS_INTERVAL=0.02 " + render + " -q");
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(quiet.out, "") << "-q drops render's summary";
}

}  // namespace
