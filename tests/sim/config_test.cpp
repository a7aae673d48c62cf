// Configuration: defaults, the preset file, and one-line errors that name the key.

#include <gtest/gtest.h>

#include "lvbrt/base/error.h"
#include "lvbrt/sim/memsys/memory_config.h"
#include "support/test_scenes.h"

namespace lvbrt::sim {
namespace {

std::filesystem::path config_file(const char* name) { return std::filesystem::path(LVBRT_SOURCE_DIR) / "configs" / name; }

TEST(MemoryConfig, DefaultsAreTable2AndTheGddr3Preset) {
  const MemoryConfig c;
  struct Row {
    const char* name;
    std::uint32_t count, l1_kb, l1_ways, l2_kb, l2_ways;
  };
  // Table 2 of the seed paper (tni-simulator.md §1.1).
  const Row table2[] = {{"trv", 24, 8, 2, 128, 2}, {"list", 12, 4, 2, 32, 2}, {"ist", 12, 16, 4, 128, 2}};
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(table2[i].name);
    EXPECT_EQ(c.units[i].name, table2[i].name);
    EXPECT_EQ(c.units[i].count, table2[i].count);
    EXPECT_EQ(c.units[i].l1.geometry.size_bytes, table2[i].l1_kb * 1024);
    EXPECT_EQ(c.units[i].l1.geometry.ways, table2[i].l1_ways);
    EXPECT_EQ(c.units[i].l2.geometry.size_bytes, table2[i].l2_kb * 1024);
    EXPECT_EQ(c.units[i].l2.geometry.ways, table2[i].l2_ways);
    EXPECT_EQ(c.units[i].l1.validate(), "");
    EXPECT_EQ(c.units[i].l2.validate(), "");
  }
  EXPECT_EQ(c.dram.validate(), "");
}

TEST(MemoryConfig, PresetAndDefaultFilesEqualTheBuiltInDefaults) {
  const nlohmann::json defaults = to_json(MemoryConfig{});
  EXPECT_EQ(to_json(load_memory_config(config_file("gddr3_k4j52324qh.toml"))), defaults);
  EXPECT_EQ(to_json(load_memory_config(config_file("sim_mem_default.toml"))), defaults);
}

TEST(MemoryConfig, PartialFilesOverrideOnlyWhatTheyName) {
  const MemoryConfig c = parse_memory_config("[clock]\ndram_mhz = 800\n[l2.trv]\nbanks = 8\n[dram]\nscheduler = \"fcfs\"\n", "x.toml");
  EXPECT_EQ(c.dram_mhz, 800u);
  EXPECT_EQ(c.units[0].l2.geometry.banks, 8u);
  EXPECT_EQ(c.units[1].l2.geometry.banks, MemoryConfig{}.units[1].l2.geometry.banks);
  EXPECT_EQ(c.dram.scheduler, "fcfs");
}

std::string error_of(const std::string& text) {
  try {
    parse_memory_config(text, "cfg.toml");
  } catch (const InputError& e) {
    return std::string(e.what());
  }
  return "no error";
}

TEST(MemoryConfig, UnknownKeysAndBadValuesGiveOneLineNamingKeyAndLine) {
  EXPECT_EQ(error_of("[dram]\nchannels = 8\nschedular = \"fcfs\"\n"), "cfg.toml:3: dram.schedular: unknown key");
  EXPECT_EQ(error_of("[dram.timing]\ntRCD = -3\n"), "cfg.toml:2: dram.timing.tRCD: must be between 1 and 1048576, got -3");
  EXPECT_EQ(error_of("[trv]\nl1 = { size_kb = \"big\" }\n"), "cfg.toml:2: trv.l1.size_kb: expected an integer, got a string");
  EXPECT_EQ(error_of("[dram]\nscheduler = \"lifo\"\n"), "cfg.toml:2: dram.scheduler: unknown scheduler 'lifo' (known: frfcfs, fcfs)");
  EXPECT_EQ(error_of("[trv]\nl1 = { size_kb = 6 }\n"),
            "cfg.toml:2: trv.l1.size_kb: size / (assoc x line) must be a power of two (the set count)");
  EXPECT_EQ(error_of("[l2.ist]\nhit_latency = 0\n"), "cfg.toml:1: l2.ist.hit_latency: must be at least 1 for an L2");
  EXPECT_EQ(error_of("[frobnicate]\nx = 1\n"), "cfg.toml:1: frobnicate: unknown key");
  EXPECT_EQ(error_of("[sim]\nskip_idle = 1\n"), "cfg.toml:2: sim.skip_idle: expected true or false, got an integer");
  EXPECT_EQ(error_of("[dram]\nmap = \"RRBBCCSS\"\n"), "cfg.toml:2: dram.map: 2 bank bits (B) do not match nbk = 8");
  // Default timing, tRFC 60, 4096-byte lines (128 atoms of 32 B, 2 cycles apart): the other
  // parameters 126 + 60, turnarounds 7 + 15 + 20, burst 2, columns 256: 486 DRAM cycles.
  EXPECT_EQ(error_of("[dram]\nrefresh = true\n[dram.timing]\ntREFI = 486\ntRFC = 60\n"),
            "cfg.toml:4: dram.timing.tREFI: must be longer than 486 DRAM cycles (a request's worst path: the other timing "
            "parameters added up), or refreshes can starve every request");
  EXPECT_NO_THROW(parse_memory_config("[dram]\nrefresh = true\n[dram.timing]\ntREFI = 487\ntRFC = 60\n", "cfg.toml"));
  const std::string syntax = error_of("[dram\n");
  EXPECT_EQ(syntax.rfind("cfg.toml:1: ", 0), 0u) << syntax;
  for (const std::string& e : {error_of("[dram]\nx=1\n"), syntax}) EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_THROW(load_memory_config("/no/such/config.toml"), InputError);
}

}  // namespace
}  // namespace lvbrt::sim
