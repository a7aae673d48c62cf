// The simulator's configuration (configs/tni_default.toml); `lvbrt sim` end to end is
// sim_cli_test.cpp.

#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "lvbrt/base/error.h"
#include "lvbrt/sim/units/tni_config.h"

namespace lvbrt::sim {
namespace {

std::filesystem::path config_file(const char* name) {
  return std::filesystem::path(LVBRT_SOURCE_DIR) / "configs" / name;
}

TEST(TniConfig, DefaultsAreThePapersLatenciesAndTable2) {
  const TniConfig c;
  EXPECT_EQ(c.trv.latency, 8u);
  EXPECT_EQ(c.list.latency, 2u);
  EXPECT_EQ(c.ist.latency, 36u);
  EXPECT_EQ(c.memory.core_mhz, 1000u);
  EXPECT_EQ(c.memory.units[0].count, 24u);
  EXPECT_EQ(c.memory.units[1].count, 12u);
  EXPECT_EQ(c.memory.units[2].count, 12u);
  EXPECT_EQ(c.trv.short_stack, 4u);
  EXPECT_EQ(c.frame.width, 1920u);
  EXPECT_EQ(c.frame.height, 1080u);
  EXPECT_EQ(c.frame.schedule, Schedule::kTwoPass);
  EXPECT_FALSE(c.frame.skip_backfacing_lights);
  EXPECT_EQ(c.ist.triangle_bytes, 48u);
}

TEST(TniConfig, TheDefaultFileEqualsTheBuiltInDefaults) {
  EXPECT_EQ(to_json(load_tni_config(config_file("tni_default.toml"))), to_json(TniConfig{}));
}

TEST(TniConfig, PartialFilesOverrideOnlyWhatTheyName) {
  const TniConfig c = parse_tni_config(
      "[trv]\nlatency = 5\nrestart = \"root\"\ncount = 4\n[ist]\ntriangle_bytes = 64\n[frame]\nschedule = "
      "\"interleaved\"\nwidth = 64\n[lvb]\nstorage = \"list_header\"\n[l2.ist]\nhit_latency = 3\n",
      "t.toml");
  EXPECT_EQ(c.trv.latency, 5u);
  EXPECT_EQ(c.trv.restart, StackRestart::kRoot);
  EXPECT_EQ(c.memory.units[0].count, 4u);
  EXPECT_EQ(c.ist.triangle_bytes, 64u);
  EXPECT_EQ(c.frame.schedule, Schedule::kInterleaved);
  EXPECT_EQ(c.frame.width, 64u);
  EXPECT_EQ(c.frame.height, 1080u);
  EXPECT_EQ(c.lvb.storage, LvbStorage::kListHeader);
  EXPECT_EQ(c.memory.units[2].l2.geometry.hit_latency, 3u);
  EXPECT_EQ(c.list.latency, 2u);
}

TEST(TniConfig, BadKeysAndValuesNameFileLineAndKey) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"[trv]\nlatncy = 3\n", "t.toml:2: trv.latncy: unknown key"},
      {"[trv]\nlatency = 0\n", "t.toml:2: trv.latency: must be between 1 and 10000, got 0"},
      {"[trv]\nrestart = \"sideways\"\n", "t.toml:2: trv.restart: expected one of \"pushdown\", \"root\", \"full_stack\", got \"sideways\""},
      {"[ist]\ntriangle_bytes = 50\n", "t.toml:2: ist.triangle_bytes: must be 48 or 64, got 50"},
      {"[list]\nleaf_mode = \"burst\"\n", "t.toml:2: list.leaf_mode: only \"sequential\" is modelled, got \"burst\""},
      {"[frame]\nschedule = 2\n", "t.toml:2: frame.schedule: expected a string, got an integer"},
      {"[frame]\nwidth = 0\n", "t.toml:2: frame.width: must be between 1 and 32768, got 0"},
      {"[shadr]\nlatency = 1\n", "t.toml:1: shadr: unknown key"},
      {"[dram]\nchannels = 0\n", "t.toml:2: dram.channels: must be between 1 and 64, got 0"},
      {"[ist]\ncount = 0\n", "t.toml:2: ist.count: at least one intersection unit is needed"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    try {
      parse_tni_config(c.text, "t.toml");
      FAIL() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), c.message);
    }
  }
}

}  // namespace
}  // namespace lvbrt::sim
