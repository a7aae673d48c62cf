// `lvbrt sim` end to end: the frame's report and JSON, --verify, bad input, and the
// conventions every subcommand shares (issue 23): its JSON declared before the work and
// written complete or not at all, `-` for stdout, options that would do nothing refused, the
// frame size, -q, progress lines with the time left.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <nlohmann/json.hpp>

#include "support/cli_runner.h"

namespace {

using lvbrt::testing::CliRun;
using lvbrt::testing::folder_names;
using lvbrt::testing::fresh_folder;
using lvbrt::testing::quoted_path;
using lvbrt::testing::read_text;
using lvbrt::testing::run_shell;

CliRun lvbrt(const std::string& args) { return lvbrt::testing::run_lvbrt(args); }

TEST(SimCli, FrameJsonTextAndVerify) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("sim_frame");
  const std::string json = (dir / "frame.json").string();
  const CliRun r = lvbrt("sim builtin:city --width 32 --height 18 --lvb exact --lvb-bounds tight --verify --json " + json);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "no progress output from a short run without a terminal: " << r.err;
  EXPECT_NE(r.out.find("pass         primary"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0 closest-hit and 0 shadow answers differ"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(read_text(json));
  EXPECT_EQ(j["result"]["rays"]["primary"], 32 * 18);
  EXPECT_EQ(j["result"]["verify"]["closest_mismatches"], 0);
  EXPECT_EQ(j["result"]["verify"]["shadow_mismatches"], 0);
  EXPECT_EQ(j["config"]["frame"]["width"], 32);
  EXPECT_EQ(j["lvb"]["mode"], "exact");
  EXPECT_EQ(j["lvb"]["bounds"], "tight");
  EXPECT_GT(j["result"]["cycles"]["shadow"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(j["result"]["cycles"]["all"].get<std::uint64_t>(),
            j["result"]["passes"][0]["cycles"].get<std::uint64_t>() + j["result"]["passes"][1]["cycles"].get<std::uint64_t>());
  // The host the simulation speed was measured on.
  EXPECT_FALSE(j["host"]["cpu_model"].get<std::string>().empty());
  EXPECT_EQ(j["host"]["embree"].get<std::string>().substr(0, 2), "3.");
  EXPECT_EQ(folder_names(dir), std::vector<std::string>{"frame.json"}) << "no temporary file left";
}

TEST(SimCli, BadInputExitsTwoWithOneLine) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("sim_bad");
  std::ofstream(dir / "bad.toml") << "[trv]\nshort_stack = 65\n";
  // Up to 64 rays a pixel: several TiB of rays and hits at 32768x32768.
  std::ofstream(dir / "deep.toml") << "[frame]\nmax_depth = 64\n";
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"sim builtin:city --config " + quoted_path(dir / "bad.toml"), "short_stack: must be between 1 and 64, got 65"},
      {"sim builtin:city --config /nonexistent.toml", "/nonexistent.toml"},
      {"sim builtin:city --lvb maybe", "--lvb"},
      {"sim builtin:city --schedule sometimes", "--schedule"},
      {"sim nosuch.aff", "nosuch.aff"},
      // 2^30 pixels' rays and hits: refused before anything is allocated, with the estimate.
      {"sim builtin:city --width 32768 --height 32768 --config " + quoted_path(dir / "deep.toml"),
       "lvbrt: error: a 32768x32768 frame (max depth 64) needs about "},
      {"sim builtin:city --width abc", "lvbrt: error: --width: expected an integer, found 'abc'"},
      {"sim builtin:city -t nan", "lvbrt: error: --time: non-finite number 'nan'"},
      {"sim builtin:city --width 40000 --height 10", "--width: the simulated frame is at most 32768 pixels on a side, got 40000"},
      {"sim builtin:city --height 32768", "--height 32768: keeping the configuration's frame 1920x1080 aspect ratio makes the width 58254, more than 32768"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const CliRun r = lvbrt(c.args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const CliRun huge = lvbrt("sim builtin:city --width 32768 --height 32768 --config " + quoted_path(dir / "deep.toml"));
  EXPECT_NE(huge.err.find("of host memory (the memory system, the rays and their hits), more than the "), std::string::npos)
      << huge.err;
  EXPECT_NE(huge.err.find(" of memory available; lower --width/--height"), std::string::npos) << huge.err;
}

TEST(SimCli, OptionsThatWouldDoNothingAreRefused) {
  LVBRT_REQUIRE_CLI();
  for (const char* args : {"sim builtin:cornell --width 8 --height 8 --lvb-bounds cell",
                           "sim builtin:cornell --width 8 --height 8 --lvb off --lvb-bounds tight"}) {
    const CliRun r = lvbrt(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(r.err, "lvbrt: error: --lvb-bounds: only with --lvb paper or exact\n") << args;
  }
  EXPECT_NE(lvbrt("sim builtin:cornell --texture-path /tmp").err.find("--texture-path: built-in scenes use no texture files"),
            std::string::npos);
  // (The bounds default to render's, lvb's and bench lvb's: RenderOptions.EveryLvbCommandDefaultsToTheSameBounds.)
  const CliRun off = lvbrt("sim builtin:cornell --width 8 --height 8 --json -");
  ASSERT_EQ(off.status, 0) << off.err;
  EXPECT_TRUE(nlohmann::json::parse(off.out)["lvb"]["bounds"].is_null()) << "no bits, no bounds";
}

TEST(SimCli, OneFrameDimensionKeepsTheConfigurationsAspectRatio) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("sim_size");
  std::ofstream(dir / "square.toml") << "[frame]\nwidth = 40\nheight = 40\n";
  struct Case {
    std::string args;
    int width, height;
  };
  for (const Case& c : {Case{"--width 32", 32, 18}, Case{"--height 9", 16, 9}, Case{"--width 8 --height 8", 8, 8},
                        Case{"--config " + quoted_path(dir / "square.toml") + " --width 12", 12, 12},
                        Case{"--config " + quoted_path(dir / "square.toml"), 40, 40}}) {
    const CliRun r = lvbrt("sim builtin:cornell --json - " + c.args);
    ASSERT_EQ(r.status, 0) << c.args << "\n" << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["config"]["frame"]["width"], c.width) << c.args;
    EXPECT_EQ(j["config"]["frame"]["height"], c.height) << c.args;
    EXPECT_EQ(j["result"]["rays"]["primary"], c.width * c.height) << c.args;
  }
}

TEST(SimOutputs, TheJsonIsCheckedFirstAndCompleteOrAbsent) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("sim_outputs");
  const std::string frame = "sim builtin:cornell --width 8 --height 8";
  // A missing folder is refused before the scene is loaded (the bad scene would fail later).
  const CliRun missing = lvbrt("sim /no/such/scene.aff --json " + quoted_path(dir / "no" / "a.json"));
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err, "lvbrt: error: --json: cannot write '" + (dir / "no" / "a.json").string() + "': no such folder '" +
                             (dir / "no").string() + "'\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "no"));
  // A failed run leaves an existing JSON as it was and no temporary file.
  std::ofstream(dir / "kept.json") << "old";
  EXPECT_EQ(lvbrt("sim /no/such/scene.aff --json " + quoted_path(dir / "kept.json")).status, 2);
  EXPECT_EQ(read_text(dir / "kept.json"), "old");
  // A write that fails (RLIMIT_FSIZE standing in for a full disk) is an error naming the file.
  const CliRun full = run_shell("cd " + quoted_path(dir) + " && trap '' XFSZ && ulimit -f 4 && \"$LVBRT\" " + frame +
                                " --json big.json");
  EXPECT_EQ(full.status, 1) << full.err;
  EXPECT_EQ(full.err, "lvbrt: error: cannot write 'big.json': File too large\n");
  EXPECT_EQ(folder_names(dir), std::vector<std::string>{"kept.json"});
  // -: the JSON on stdout, the report moves to stderr; a full stdout is an error.
  const CliRun dash = run_shell("cd " + quoted_path(dir) + " && \"$LVBRT\" " + frame + " --json -");
  ASSERT_EQ(dash.status, 0) << dash.err;
  EXPECT_EQ(nlohmann::json::parse(dash.out)["schema"]["name"], "lvbrt.sim");
  EXPECT_NE(dash.err.find("pass         primary"), std::string::npos) << dash.err;
  EXPECT_EQ(folder_names(dir), std::vector<std::string>{"kept.json"}) << "no file named '-'";
  for (const std::string& args : {frame + " --json -", frame}) {
    const CliRun r = run_shell("\"$LVBRT\" " + args + " >/dev/full");
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_NE(r.err.find("lvbrt: error: cannot write to standard output: No space left on device\n"), std::string::npos)
        << args << "\n" << r.err;
  }
}

TEST(SimCli, QuietDropsTheReportOnlyWhenTheJsonHoldsTheResults) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("sim_quiet");
  const std::string frame = "sim builtin:cornell --width 8 --height 4";
  // Without --json the report is the result: -q keeps it.
  const CliRun text = lvbrt(frame + " -q");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("pass         primary"), std::string::npos) << text.out;
  // With --json FILE the report is a summary, dropped as render's; -q counts before the subcommand too.
  for (const std::string& args : {frame + " -q --json " + quoted_path(dir / "a.json"),
                                  "-q " + frame + " --json " + quoted_path(dir / "b.json")}) {
    const CliRun r = lvbrt(args);
    ASSERT_EQ(r.status, 0) << args << "\n" << r.err;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_EQ(r.err, "") << args;
  }
  EXPECT_EQ(nlohmann::json::parse(read_text(dir / "b.json"))["result"]["rays"]["primary"], 32);
  EXPECT_EQ(folder_names(dir), (std::vector<std::string>{"a.json", "b.json"}));
  // One -q/--quiet: the shared flag, not a second definition of the subcommand's own.
  const CliRun help = lvbrt("sim --help");
  EXPECT_EQ(help.status, 0);
  std::size_t flags = 0;
  for (std::size_t at = help.out.find("--quiet"); at != std::string::npos; at = help.out.find("--quiet", at + 1)) ++flags;
  EXPECT_EQ(flags, 1u) << help.out;
}

TEST(SimCli, ProgressLinesWithTheTimeLeftAndNoneWhenQuiet) {
  LVBRT_REQUIRE_CLI();
  // About 185,000 rays (two lights): the frame reports its progress every 65,536, so twice, the
  // second time with a rate to estimate from.
  const std::string frame = "LVBRT_PROGRESS_INTERVAL=0 \"$LVBRT\" sim builtin:cornell --width 256 --height 256";
  const CliRun r = run_shell(frame);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(R"(^sim: \d+% \(\d+ of \d+\))"))) << r.err;
  EXPECT_NE(r.err.find(" left\n"), std::string::npos) << "an estimate of the time left: " << r.err;
  // Quiet prints nothing at any size; a small frame says so at a fraction of the cost (ASan).
  const CliRun quiet = run_shell("LVBRT_PROGRESS_INTERVAL=0 \"$LVBRT\" sim builtin:cornell --width 64 --height 64 -q");
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
}

}  // namespace
