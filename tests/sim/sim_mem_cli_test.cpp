// `lvbrt sim-mem` end to end: exit codes, one-line errors, text and JSON output, traces.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "lvbrt/sim/memsys/trace.h"
#include "support/cli_runner.h"

namespace {

using lvbrt::testing::CliRun;
using lvbrt::testing::read_text;

CliRun lvbrt(const std::string& args) { return lvbrt::testing::run_lvbrt(args); }


TEST(SimMemCli, SyntheticJsonAnswersEveryRequest) {
  LVBRT_REQUIRE_CLI();
  for (const char* kind : {"stream", "random", "strided"}) {
    SCOPED_TRACE(kind);
    const CliRun r = lvbrt(std::string("sim-mem --synthetic ") + kind + " --count 3000 --requesters 12 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << "no progress output when stderr is not a terminal: " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["stats"]["requests"]["answered"], 3000);
    EXPECT_EQ(j["result"]["requests"], 3000);
    EXPECT_EQ(j["config"]["dram"]["timing"]["tRCD"], 12);
    EXPECT_TRUE(j["stats"]["dram"]["ch0"].contains("bandwidth_gbps"));
    EXPECT_TRUE(j["stats"]["l1"]["trv"].contains("merged_misses"));
  }
}

TEST(SimMemCli, TextTraceAndBinaryRoundTripGiveTheSameStatistics) {
  LVBRT_REQUIRE_CLI();
  const std::string trace = lvbrt::testing::test_data("sim/small_trace.txt").string();
  const CliRun text = lvbrt("sim-mem " + trace);
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("l2 trv"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("GB/s"), std::string::npos);
  const std::string bin = ::testing::TempDir() + "trace_" + std::to_string(::getpid()) + ".bin";
  const CliRun a = lvbrt("sim-mem " + trace + " --json --save " + bin);
  const CliRun b = lvbrt("sim-mem " + bin + " --json");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["stats"], jb["stats"]);
  EXPECT_EQ(ja["stats"]["l2"]["trv"]["merged_misses"], 1);
  EXPECT_EQ(ja["stats"]["l1"]["trv"]["merged_misses"], 1);
  EXPECT_EQ(ja["stats"]["requests"]["hits"], 1);
  const CliRun no_skip = lvbrt("sim-mem " + bin + " --json --no-skip");
  EXPECT_EQ(nlohmann::json::parse(no_skip.out)["stats"], ja["stats"]);
  std::remove(bin.c_str());
}

TEST(SimMemCli, BadInputExitsTwoWithOneLine) {
  LVBRT_REQUIRE_CLI();
  const std::string data = lvbrt::testing::test_data("sim").string();
  const std::string bad_trace = ::testing::TempDir() + "bad_" + std::to_string(::getpid()) + ".txt";
  std::ofstream(bad_trace) << "0 0 0x10\n1 99 0x20\n";
  // A cycle past 2^40 would overflow the picosecond time base at the slowest core clock.
  const std::string late_trace = ::testing::TempDir() + "late_" + std::to_string(::getpid()) + ".txt";
  std::ofstream(late_trace) << "0 0 0x10\n1099511627777 0 0x20\n";
  const std::string late_binary = ::testing::TempDir() + "late_" + std::to_string(::getpid()) + ".bin";
  {
    std::ofstream out(late_binary, std::ios::binary);
    lvbrt::sim::write_trace_binary(out, {{0, 0, 0x10}, {1099511627776, 1, 0x40}, {1099511627777, 2, 0x80}});
  }
  // 4096 units of 1 GiB L1s: about 1 TiB of tag arrays, more than any test machine holds.
  const std::string huge_config = ::testing::TempDir() + "huge_" + std::to_string(::getpid()) + ".toml";
  std::ofstream(huge_config) << "[trv]\ncount = 4096\nl1 = { size_kb = 1048576 }\n";
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"sim-mem", "either TRACE or --synthetic"},
      {"sim-mem --synthetic zigzag", "unknown kind 'zigzag'"},
      {"sim-mem --synthetic stream --requesters 100", "--requesters"},
      {"sim-mem --synthetic stream --config " + data + "/unknown_key.toml", "unknown_key.toml:3: error: dram.schedular: unknown key"},
      {"sim-mem --synthetic stream --config " + data + "/bad_value.toml", "bad_value.toml:2: error: dram.timing.tRCD"},
      {"sim-mem " + bad_trace, ":2: error: requester 99 out of range (48 units)"},
      {"sim-mem /no/such/trace.txt", "/no/such/trace.txt: error: no such file"},
      {"sim-mem " + data, data + ": error: is a directory"},
      {"sim-mem /dev/null", "/dev/null: error: not a regular file"},
      {"sim-mem --synthetic stream --config " + data, data + ": error: is a directory"},
      {"sim-mem --synthetic stream --config /no/such/config.toml", "/no/such/config.toml: error: no such file"},
      {"sim-mem --synthetic stream --count abc", "error"},
      {"sim-mem " + late_trace, ":2: error: cycle 1099511627777 is after the latest one a trace may name (2^40"},
      {"sim-mem " + late_binary, "error: record 2: cycle 1099511627777 is after"},
      {"sim-mem --synthetic stream --count 1000 --interval 100000000000", "--interval: the last entry's cycle would pass 2^40"},
      {"sim-mem --synthetic stream --count 4294967296", "--count: at most 4294967295"},
      {"sim-mem --synthetic stream --config " + huge_config, "huge_" + std::to_string(::getpid()) + ".toml: error: the memory system needs about"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const CliRun r = lvbrt(c.args);
    EXPECT_EQ(r.status, 2);
    EXPECT_TRUE(r.out.empty());
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  for (const std::string& f : {bad_trace, late_trace, late_binary, huge_config}) std::remove(f.c_str());
}

}  // namespace
