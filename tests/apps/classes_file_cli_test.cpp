// `lvbrt classes --save FILE` and `lvbrt render --lvb classes --classes-file FILE`: the saved
// classes render like computed ones on both engines; a file made for another scene, kd-tree,
// light set or depth, or damaged, is refused with one line naming it and exit status 2, and
// no output is left behind; the memory budget must hold the root classes.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "lvbrt/base/file_bytes.h"
#include "support/cli_runner.h"

namespace lvbrt {
namespace {

using testing::CliRun;
using testing::folder_names;
using testing::fresh_folder;
using testing::quoted_path;
using testing::read_text;
using testing::run_lvbrt;

const std::string kSmall = " --width 48 --height 36";

std::string read_bytes(const std::filesystem::path& p) { return read_file_bytes(p); }

// Saves cornell's classes at depth 1 in `dir`/cornell.classes.
std::filesystem::path save_cornell(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "cornell.classes";
  const CliRun r = run_lvbrt("classes builtin:cornell --depth 1 --save " + quoted_path(file));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("lvbrt: wrote the classes to " + file.string()), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("depth limit 1"), std::string::npos) << "the report stays on stdout: " << r.out;
  return file;
}

TEST(ClassesFileCli, LoadedClassesRenderLikeComputedOnesOnBothEngines) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("classes_file_render");
  const auto file = save_cornell(dir);
  const std::string base = "render builtin:cornell" + kSmall + " --engine both --lvb classes --lvb-verify ";
  const CliRun computed = run_lvbrt(base + "--classes-depth 1 -o " + quoted_path(dir / "computed.png") + " --json " +
                                    quoted_path(dir / "computed.json"));
  ASSERT_EQ(computed.status, 0) << computed.err;
  const CliRun loaded = run_lvbrt(base + "--classes-file " + quoted_path(file) + " -o " + quoted_path(dir / "loaded.png") +
                                  " --json " + quoted_path(dir / "loaded.json"));
  ASSERT_EQ(loaded.status, 0) << loaded.err;
  EXPECT_EQ(read_bytes(dir / "loaded.png"), read_bytes(dir / "computed.png"));
  EXPECT_EQ(read_bytes(dir / "loaded.embree.png"), read_bytes(dir / "computed.embree.png"));
  const nlohmann::json a = nlohmann::json::parse(read_text(dir / "computed.json"));
  const nlohmann::json b = nlohmann::json::parse(read_text(dir / "loaded.json"));
  for (std::size_t e = 0; e < 2; ++e) {
    const nlohmann::json& ca = a["renders"][e]["classes"];
    const nlohmann::json& cb = b["renders"][e]["classes"];
    EXPECT_EQ(cb["depth"], 1) << "the depth comes from the file";
    EXPECT_EQ(cb["preprocess_seconds"], 0.0) << "nothing was computed";
    EXPECT_EQ(cb["memory_bytes"], ca["memory_bytes"]);
    ASSERT_EQ(ca["per_light"].size(), cb["per_light"].size());
    for (std::size_t l = 0; l < ca["per_light"].size(); ++l)
      for (const char* key : {"tests", "decided_lit", "decided_shadowed", "traced", "wrong_lit", "wrong_shadowed"})
        EXPECT_EQ(cb["per_light"][l][key], ca["per_light"][l][key]) << key;
  }
  // --classes-depth may be given when it agrees with the file.
  EXPECT_EQ(run_lvbrt("render builtin:cornell" + kSmall + " --lvb classes --classes-depth 1 --classes-file " +
                      quoted_path(file) + " -o " + quoted_path(dir / "agreed.png"))
                .status,
            0);
}

TEST(ClassesFileCli, FilesForSomethingElseOrDamagedAreRefused) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("classes_file_refused");
  const auto file = save_cornell(dir);
  const std::string bytes = read_bytes(file);
  std::ofstream(dir / "cut.classes", std::ios::binary).write(bytes.data(), std::streamsize(bytes.size() - 9));
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  std::ofstream(dir / "flipped.classes", std::ios::binary) << flipped;
  std::ofstream(dir / "junk.classes") << "not a class file\n";
  const auto before = folder_names(dir);

  struct Case {
    std::string scene_options;  // after "render builtin:cornell"
    std::string file;
    std::string message;  // after "FILE: error: "
  };
  const std::string redo = "; recompute it with 'lvbrt classes --save'\n";
  const std::string f = file.string();
  for (const Case& c : {
           Case{" --tessellation 12", f, "made for other geometry (scene 'builtin:cornell', "},
           Case{" --kd-preset pbrt", f, "made for another kd-tree of this geometry (other --kd-preset or --kd-* options)" + redo},
           Case{" --kd-max-depth 3", f, "made for another kd-tree of this geometry"},
           Case{" --light 0,1,0", f, "made for 2 lights, the scene has 3" + redo},
           Case{" --classes-depth 2", f, "made with depth 1, not the --classes-depth 2 asked for\n"},
           Case{"", (dir / "cut.classes").string(), "truncated file\n"},
           Case{"", (dir / "flipped.classes").string(), "corrupt file (checksum mismatch)\n"},
           Case{"", (dir / "junk.classes").string(), "not an lvbrt class file\n"},
           Case{"", (dir / "missing.classes").string(), ""},
       }) {
    const CliRun r = run_lvbrt("render builtin:cornell" + kSmall + c.scene_options + " --lvb classes --classes-file " +
                               quoted_path(c.file) + " -o " + quoted_path(dir / "out.png") + " --json " +
                               quoted_path(dir / "out.json"));
    EXPECT_EQ(r.status, 2) << c.scene_options << " " << c.file << "\n" << r.err;
    EXPECT_EQ(r.err.find(c.file + ": error: " + c.message), 0u) << c.scene_options << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    EXPECT_EQ(folder_names(dir), before) << "no output, no temporary file left: " << c.scene_options;
  }
}

TEST(ClassesFileCli, ClassesFileOnlyWithLvbClasses) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("classes_file_modes");
  for (const std::string mode : {"", " --lvb off", " --lvb paper", " --lvb exact", " --lvb cache"}) {
    const CliRun r = run_lvbrt("render builtin:cornell" + kSmall + mode + " --classes-file x.classes -o " +
                               quoted_path(dir / "out.png"));
    EXPECT_EQ(r.status, 2) << mode;
    EXPECT_EQ(r.err, "lvbrt: error: --classes-file: only with --lvb classes or classes+cache\n") << mode;
  }
  EXPECT_TRUE(folder_names(dir).empty());
}

TEST(ClassesFileCli, SaveFollowsTheOutputConventions) {
  LVBRT_REQUIRE_CLI();
  const auto dir = fresh_folder("classes_file_save");
  // The budget must hold one 4-byte entry per triangle and light.
  const CliRun small = run_lvbrt("classes builtin:cornell --max-memory 0.001 --save " + quoted_path(dir / "c.classes"));
  EXPECT_EQ(small.status, 2);
  EXPECT_EQ(small.err.find("lvbrt: error: --max-memory: 0.001 MiB cannot hold the root classes ("), 0u) << small.err;
  EXPECT_NE(small.err.find(" triangles x 2 lights x 4 bytes = "), std::string::npos) << small.err;
  EXPECT_EQ(std::count(small.err.begin(), small.err.end(), '\n'), 1) << small.err;
  EXPECT_TRUE(folder_names(dir).empty()) << "no half-written --save";
  // A missing folder, and --save - beside --json's report on stdout.
  const CliRun missing = run_lvbrt("classes builtin:cornell --depth 0 --save " + quoted_path(dir / "no" / "c.classes"));
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err.find("lvbrt: error: --save: "), 0u) << missing.err;
  const CliRun both = run_lvbrt("classes builtin:cornell --depth 0 --json --save -");
  EXPECT_EQ(both.status, 2);
  EXPECT_EQ(both.err, "lvbrt: error: --save -: standard output carries --json's report; name a file\n");
  // --save - writes the file on stdout and the report on stderr.
  const CliRun piped = run_lvbrt("classes builtin:cornell --depth 0 --save -");
  ASSERT_EQ(piped.status, 0) << piped.err;
  EXPECT_EQ(piped.out.substr(0, 8), "LVBRTCLS");
  EXPECT_NE(piped.err.find("depth limit 0"), std::string::npos) << piped.err;
  // --json says what was saved, with time, memory and the shares per light.
  const CliRun json = run_lvbrt("classes builtin:cornell --depth 0 --json --save " + quoted_path(dir / "j.classes"));
  ASSERT_EQ(json.status, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["saved"], (dir / "j.classes").string());
  EXPECT_GT(j["memory_bytes"].get<double>(), 0);
  EXPECT_GE(j["seconds"].get<double>(), 0);
  EXPECT_EQ(j["per_light"].size(), 2u);
  EXPECT_TRUE(std::filesystem::exists(dir / "j.classes"));
}

}  // namespace
}  // namespace lvbrt
