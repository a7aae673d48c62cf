// Conventions every subcommand follows (issue 23): checked writes to stdout and files,
// numeric options that refuse what they cannot use, -q everywhere, `lvbrt help`, plurals,
// versioned JSON with provenance, and the demo's culling.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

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

// One small run of each subcommand, with its JSON on stdout.
const char* const kJsonRuns[][2] = {
    {"lvbrt.info", "info builtin:cornell --json"},
    {"lvbrt.lvb", "lvb builtin:cornell --width 16 --height 16 --json"},
    {"lvbrt.bench.accel", "bench accel builtin:cornell --width 16 --height 16 --repeats 1 --random-rays 100 --json"},
    {"lvbrt.bench.lvb", "bench lvb builtin:cornell --width 16 --height 16 --repeats 1 --json"},
    {"lvbrt.sim-mem", "sim-mem --synthetic stream --count 64 --json"},
    {"lvbrt.render", "render builtin:cornell --width 8 --height 8 -o /dev/null --json -"},
    {"lvbrt.sim", "sim builtin:cornell --width 8 --height 8 --json -"},
    {"lvbrt.classes", "classes builtin:cornell --depth 0 --json"},
};

TEST(CliOutputs, AFailedWriteToStandardOutputIsAnError) {
  LVBRT_REQUIRE_CLI();
  // JSON written at once, JSON larger than stdio's buffer, text reports (lvbrt sim's:
  // SimOutputs.*).
  for (const char* args : {"info builtin:cornell --json", "sim-mem --synthetic stream --count 64 --json",
                           "render builtin:cornell --width 8 --height 8 -o /dev/null --json -", "info builtin:cornell",
                           "sim-mem --synthetic stream --count 64", "classes builtin:cornell --depth 0 --json"}) {
    const CliRun r = run_shell("\"$LVBRT\" " + std::string(args) + " >/dev/full");
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_NE(r.err.find("lvbrt: error: cannot write to standard output: "), std::string::npos) << args << r.err;
  }
  const CliRun json = run_shell("\"$LVBRT\" sim-mem --synthetic stream --count 64 --json >/dev/full");
  EXPECT_EQ(json.err, "lvbrt: error: cannot write to standard output: No space left on device\n");
}

TEST(CliOutputs, SavedFilesAreCompleteOrAbsent) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("cli_save_full");
  // lvb --save, sim-mem --save and bench accel --dump write through the same checked path as
  // render's outputs.
  const CliRun lvb = run_shell("cd " + quoted_path(dir) + " && trap '' XFSZ && ulimit -f 4 && \"$LVBRT\" lvb builtin:cornell --save c.lvb");
  EXPECT_EQ(lvb.status, 1) << lvb.err;
  EXPECT_EQ(lvb.err, "lvbrt: error: cannot write 'c.lvb': File too large\n");
  const CliRun sim = run_shell("cd " + quoted_path(dir) + " && trap '' XFSZ && ulimit -f 4 && \"$LVBRT\" sim-mem --synthetic random --count 2000 --save t.bin");
  EXPECT_EQ(sim.status, 1) << sim.err;
  EXPECT_EQ(sim.err, "lvbrt: error: cannot write 't.bin': File too large\n");
  // bench accel --dump: about 7.5 KiB of query results.
  const CliRun dump = run_shell("cd " + quoted_path(dir) + " && trap '' XFSZ && ulimit -f 4 && \"$LVBRT\" bench accel builtin:cornell "
                                "--width 16 --height 16 --repeats 1 --random-rays 100 -q --dump d.bin");
  EXPECT_EQ(dump.status, 1) << dump.err;
  EXPECT_EQ(dump.err, "lvbrt: error: cannot write 'd.bin': File too large\n");
  EXPECT_TRUE(folder_names(dir).empty());
  for (const std::string& args : {"lvb builtin:cornell --save " + quoted_path(dir / "no" / "c.lvb"),
                                  "sim-mem --synthetic stream --count 8 --save " + quoted_path(dir / "no" / "t.txt"),
                                  "bench accel builtin:cornell --dump " + quoted_path(dir / "no" / "d.bin")}) {
    const CliRun r = lvbrt(args);
    EXPECT_EQ(r.status, 2) << args;
    const std::string option = args.starts_with("bench") ? "--dump" : "--save";
    EXPECT_NE(r.err.find(option + ": cannot write '" + (dir / "no").string()), std::string::npos) << r.err;
  }
  EXPECT_TRUE(folder_names(dir).empty());
}

TEST(CliOptions, NumbersMustBeFiniteAndWellFormed) {
  LVBRT_REQUIRE_CLI();
  struct Case {
    const char* args;
    const char* message;
  };
  const Case cases[] = {
      {"info builtin:city -t nan", "--time: non-finite number 'nan'"},
      {"info builtin:city --time inf", "--time: non-finite number 'inf'"},
      {"info builtin:city --fov nan", "--fov: non-finite number 'nan'"},
      {"info builtin:city --width abc", "--width: expected an integer, found 'abc'"},
      {"info builtin:city --width 1.5", "--width: expected an integer, found '1.5'"},
      {"info builtin:city --accel --kd-empty-bonus nan", "--kd-empty-bonus: non-finite number 'nan'"},
      {"info builtin:city --accel --kd-traversal-cost 1e999", "--kd-traversal-cost: number out of range '1e999'"},
      {"sim-mem --synthetic stream --count -5", "--count: expected a non-negative integer, found '-5'"},
      {"sim-mem --synthetic stream --count 99999999999999999999999", "--count: integer out of range"},
  };
  for (const Case& c : cases) {
    const CliRun r = lvbrt(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_NE(r.err.find("lvbrt: error: " + std::string(c.message)), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const CliRun light = lvbrt("info builtin:city --light nan,1,2");
  EXPECT_EQ(light.status, 2);
}

TEST(CliOptions, OneImageDimensionKeepsTheAspectRatio) {
  LVBRT_REQUIRE_CLI();
  struct Case {
    const char* args;
    int width, height;
  };
  for (const Case& c : {Case{"--width 320", 320, 180}, Case{"--height 90", 160, 90}, Case{"--width 320 --height 320", 320, 320},
                        Case{"", 1920, 1080}}) {
    const CliRun r = lvbrt(std::string("info builtin:city --json ") + c.args);
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["camera"]["width"], c.width) << c.args;
    EXPECT_EQ(j["camera"]["height"], c.height) << c.args;
  }
}

TEST(CliOptions, SceneOptionsTheFormatCannotUseAreRefused) {
  LVBRT_REQUIRE_CLI();
  const std::string ply = lvbrt::testing::test_data("bad/ply_nan.ply").string();
  struct Case {
    std::string args, message;
  };
  for (const Case& c : {Case{"info builtin:city --detail 1", "--detail: only AFF scenes have detail levels"},
                        Case{"info builtin:city --texture-path /tmp", "--texture-path: built-in scenes use no texture files"},
                        Case{"info " + ply + " --tessellation 8", "--tessellation: PLY files have no spheres or cones"},
                        Case{"info builtin:city --kd-preset paper", "--kd-preset: only with --accel"}}) {
    const CliRun r = lvbrt(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
  }
  // --tessellation applies to the built-in scenes' spheres.
  const auto triangles = [](const std::string& args) {
    const CliRun r = lvbrt("info " + args + " --json");
    return r.status == 0 ? nlohmann::json::parse(r.out)["triangles"].get<int>() : -1;
  };
  EXPECT_LT(triangles("builtin:city --tessellation 8"), triangles("builtin:city"));
  EXPECT_LT(triangles("builtin:cornell --tessellation 8"), triangles("builtin:cornell"));
}

TEST(CliOptions, QuietWorksOnEverySubcommand) {
  LVBRT_REQUIRE_CLI();
  // Every subcommand accepts -q (CliVersion.* runs each with it; render's progress:
  // RenderProgress.*).
  for (const char* sub : {"info", "render", "lvb", "bench", "bench accel", "bench lvb", "sim-mem", "sim", "classes", "help"}) {
    const CliRun r = lvbrt(std::string(sub) + " -q --help");
    EXPECT_EQ(r.status, 0) << sub << "\n" << r.err;
    EXPECT_NE(r.out.find("-q,--quiet"), std::string::npos) << sub;
  }
  EXPECT_EQ(lvbrt("-q info builtin:cornell --json").status, 0);
  // Warnings shrink to one line.
  const auto dir = fresh_folder("cli_quiet");
  std::ofstream(dir / "empty.obj") << "# no faces\n";
  const CliRun loud = lvbrt("info " + quoted_path(dir / "empty.obj"));
  EXPECT_NE(loud.err.find("warning: no faces"), std::string::npos) << loud.err;
  const CliRun quiet = lvbrt("info " + quoted_path(dir / "empty.obj") + " -q");
  EXPECT_EQ(quiet.err, (dir / "empty.obj").string() + ": warning: 1 warning of 1 kind not shown (--quiet)\n");
}

TEST(CliMessages, HelpCommandAndPlurals) {
  LVBRT_REQUIRE_CLI();
  const CliRun help = lvbrt("help");
  EXPECT_EQ(help.status, 0);
  EXPECT_EQ(help.out, lvbrt("--help").out);
  const CliRun render = lvbrt("help render");
  EXPECT_EQ(render.status, 0);
  EXPECT_NE(render.out.find("--lvb-verify"), std::string::npos);
  EXPECT_NE(lvbrt("help bench lvb").out.find("--lvb-bounds"), std::string::npos);
  const CliRun unknown = lvbrt("help frobnicate");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_EQ(unknown.err, "lvbrt: error: help: no command 'frobnicate' (see lvbrt --help)\n");

  const std::string obj = lvbrt::testing::test_data("good/obj/two_materials.obj").string();
  const CliRun one = lvbrt("render " + obj + " --light 1,2,3 --width 8 --height 8 --threads 1 -o /dev/null");
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_NE(one.out.find("on 1 thread in"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find(" for 1 light,"), std::string::npos) << one.out;
  const CliRun lvb = lvbrt("lvb " + obj + " --light 1,2,3");
  EXPECT_NE(lvb.out.find("; 1 light;"), std::string::npos) << lvb.out;
}

TEST(CliVersion, VersionAndEveryJsonNameTheCommit) {
  LVBRT_REQUIRE_CLI();
  const CliRun version = lvbrt("--version");
  ASSERT_EQ(version.status, 0);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(version.out, m, std::regex(R"(^lvbrt (\d+\.\d+\.\d+) \(commit ([0-9a-f]{12}(-dirty)?|unknown)\)\n)")))
      << version.out;
  const std::string number = m[1], commit = m[2];
  EXPECT_TRUE(std::regex_search(version.out, std::regex(R"(\nbuilt with (g\+\+|clang) [0-9.]+; Embree 3\.[0-9.]+, oneTBB [0-9.]+)")))
      << version.out;
  if (commit != "unknown" && std::system(("git -C '" LVBRT_SOURCE_DIR "' cat-file -e " + commit.substr(0, 12) + " 2>/dev/null").c_str()) != 0)
    ADD_FAILURE() << "commit " << commit << " is not in the repository";
  // Quietly: -q leaves stderr empty on every subcommand.
  for (const auto& run : kJsonRuns) {
    const CliRun r = lvbrt(std::string(run[1]) + " -q");
    ASSERT_EQ(r.status, 0) << run[1] << "\n" << r.err;
    EXPECT_EQ(r.err, "") << run[1];
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["schema"]["name"], run[0]);
    EXPECT_EQ(j["schema"]["version"], 1);
    EXPECT_EQ(j["lvbrt"]["version"], number);
    EXPECT_EQ(j["lvbrt"]["commit"], commit);
  }
}

TEST(CliVersion, BenchmarksRecordTheMachineTheBuildAndTheThreads) {
  LVBRT_REQUIRE_CLI();
  const int n = static_cast<int>(std::thread::hardware_concurrency()) + 1;  // more than the cores
  for (const auto& run : {kJsonRuns[2], kJsonRuns[3]}) {
    const CliRun r = lvbrt(std::string(run[1]) + " --threads " + std::to_string(n));
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["threads"], n) << run[0];
    const nlohmann::json& host = j["host"];
    EXPECT_FALSE(host["cpu_model"].get<std::string>().empty());
    EXPECT_EQ(host["logical_cpus"], std::thread::hardware_concurrency());
    EXPECT_GE(host["usable_cpus"].get<int>(), 1);
    EXPECT_TRUE(std::regex_match(host["compiler"].get<std::string>(), std::regex(R"((g\+\+|clang) \d+\.\d+\.\d+)")));
    EXPECT_EQ(host["embree"].get<std::string>().substr(0, 2), "3.");
    EXPECT_FALSE(host["tbb"].get<std::string>().empty());
  }
}

TEST(CliDemo, TheReadmesFirstCommandRendersTheCityWithCullingCheckedAndTimed) {
  const std::string demo = read_text(std::filesystem::path(LVBRT_SOURCE_DIR) / "scripts" / "demo.sh");
  const std::size_t render = demo.find("render builtin:city");
  ASSERT_NE(render, std::string::npos);
  const std::string command = demo.substr(render, demo.find("\n", demo.find("--lvb", render)) - render);
  for (const char* option : {"--lvb classes", "--lvb-verify", "--lvb-baseline"})
    EXPECT_NE(command.find(option), std::string::npos) << option << " missing from: " << command;
}

TEST(CliDemo, TheReadmeOpensWithTheTwoSetupCommands) {
  const std::string readme = read_text(std::filesystem::path(LVBRT_SOURCE_DIR) / "README.md");
  const std::size_t open = readme.find("```sh\n");
  ASSERT_NE(open, std::string::npos);
  EXPECT_EQ(readme.substr(0, open), "# lvbrt\n\n") << "nothing before the commands";
  const std::size_t body = open + 6, close = readme.find("```", body);
  std::vector<std::string> commands;
  std::istringstream lines(readme.substr(body, close - body));
  for (std::string line; std::getline(lines, line);) {
    line = line.substr(0, line.find('#'));  // the comment
    commands.push_back(line.substr(0, line.find_last_not_of(' ') + 1));
  }
  EXPECT_EQ(commands, (std::vector<std::string>{"bash scripts/demo.sh", "bash scripts/test.sh"}));
}

}  // namespace
