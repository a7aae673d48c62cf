// The DRAM channel's command log replayed through the independent GDDR3 protocol checker
// (gddr3_protocol.h): literal cycles, from tni-simulator.md §1.4's table, for a case where
// each constraint is the binding one, and mixed random traffic (reads, writes, row hits and
// conflicts, refresh) in which every command is legal and every constraint binds somewhere.

#include <gtest/gtest.h>

#include <random>

#include "dram_driver.h"
#include "gddr3_protocol.h"

namespace lvbrt::sim {
namespace {

using testing::addr_of;
using testing::check_gddr3_log;
using testing::CheckedRequest;
using testing::DramBench;
using testing::Gddr3Table;
using testing::one_channel;
using testing::ProtocolReport;
using C = DramCommand;
using Item = testing::DramDriver::Item;

/// A request as the test wrote it: bank, row, column, bytes, kind and arrival.
struct Req {
  Cycle at;
  std::uint32_t bank, row, col, bytes;
  bool write;
};

struct LoggedRun {
  DramConfig cfg;
  std::vector<Req> reqs;
  std::unique_ptr<DramBench> bench;
  ProtocolReport report;

  LoggedRun(const DramConfig& c, std::vector<Req> r) : cfg(c), reqs(std::move(r)) {
    const AddressMap map(1, cfg.channel_bit, cfg.map, cfg.timing.nbk);
    std::vector<Item> items;
    for (const Req& q : reqs) items.push_back({q.at, addr_of(map, q.bank, q.row, q.col), q.bytes, q.write});
    bench = std::make_unique<DramBench>(cfg, items);
    bench->run();
    std::map<std::uint64_t, CheckedRequest> known;
    for (std::size_t i = 0; i < reqs.size(); ++i) {
      CheckedRequest k;
      k.bank = reqs[i].bank;
      k.row = reqs[i].row;
      k.write = reqs[i].write;
      k.atoms = reqs[i].bytes / 32;  // 32 B per column command: BL 4 x 4 B x 2 chips (§1.4)
      // The driver and the DRAM share a clock: a request enqueued in cycle n is seen from n + 1.
      k.visible = bench->driver.enqueued_at_.at(i) + 1;
      if (const auto d = bench->driver.done_.find(i); d != bench->driver.done_.end()) k.completed = d->second;
      known[i] = k;
    }
    report = check_gddr3_log(Gddr3Table::of(cfg), bench->log, known);
  }
  std::vector<CommandRecord> of(DramCommand kind) const { return bench->commands(kind); }
  /// Expects the commands of each listed kind at exactly these cycles.
  void expect_cycles(std::initializer_list<std::pair<DramCommand, std::vector<Cycle>>> want) const {
    for (const auto& [kind, at] : want) {
      std::vector<Cycle> got;
      for (const CommandRecord& c : of(kind)) got.push_back(c.cycle);
      EXPECT_EQ(got, at) << "command kind " << static_cast<int>(kind);
    }
  }
  /// Expects the n-th command of each listed kind bound exactly by these constraints.
  struct Bound {
    DramCommand kind;
    std::size_t n;
    std::set<std::string> by;
  };
  void expect_bound(std::initializer_list<Bound> want) const {
    for (const Bound& b : want)
      EXPECT_EQ(binding(b.kind, b.n), b.by) << "command kind " << static_cast<int>(b.kind) << " #" << b.n;
  }
  Cycle done(std::uint64_t id) const { return bench->driver.done_.at(id); }
  // The constraints that bound the n-th command of `kind` exactly.
  std::set<std::string> binding(DramCommand kind, std::size_t n) const {
    for (std::size_t i = 0; i < bench->log.size(); ++i)
      if (bench->log[i].command == kind && n-- == 0) return report.binding[i];
    return {};
  }
};

#define EXPECT_PROTOCOL_OK(run) EXPECT_TRUE((run).report.ok()) << (run).report.summary()

TEST(Gddr3Protocol, TheCheckersTableIsTheDocumentsAndTheSimulatorsDefault) {
  const Gddr3Table doc;  // typed in from tni-simulator.md §1.4
  const Gddr3Table sim = Gddr3Table::of(DramConfig{});
  using T = Gddr3Table;
  const std::pair<const char*, std::uint64_t T::*> table[] = {
      {"nbk", &T::nbk},   {"tCCD", &T::tCCD},   {"tRRD", &T::tRRD},
      {"tRCD", &T::tRCD}, {"tRAS", &T::tRAS},   {"tRP", &T::tRP},
      {"tRC", &T::tRC},   {"CL", &T::CL},       {"WL", &T::WL},
      {"tCDLR", &T::tCDLR}, {"tWR", &T::tWR},   {"burst_length", &T::burst_length},
      {"data_command_ratio", &T::data_command_ratio}};
  for (const auto& [name, field] : table) EXPECT_EQ(sim.*field, doc.*field) << name;
  // The document's derived values (§1.4, "Derived at init").
  struct Derived {
    const char* name;
    std::uint64_t got, want;
  };
  const Derived derived[] = {{"tRTW", doc.read_to_write(), 7},       {"tWTR", doc.write_to_read(), 15},
                             {"tWTP", doc.write_to_precharge(), 20}, {"tRCDWR", doc.activate_to_write(), 4},
                             {"tRTP", doc.read_to_precharge(), 2},   {"burst", doc.burst(), 2}};
  for (const Derived& d : derived) EXPECT_EQ(d.got, d.want) << d.name;
}

// The checker itself: a legal hand-written log passes, and moving any one command a cycle
// before its bound is reported under that constraint's name.
TEST(Gddr3Protocol, CheckerReportsEachConstraintBrokenByOneCycle) {
  Gddr3Table t;
  std::map<std::uint64_t, CheckedRequest> reqs;
  reqs[1] = {0, 1, false, 2, 1, std::nullopt};  // bank 0 row 1, 64 B read
  reqs[2] = {0, 1, true, 1, 1, std::nullopt};   // bank 0 row 1, write
  reqs[3] = {1, 4, false, 1, 1, std::nullopt};  // bank 1 row 4, read
  reqs[4] = {0, 2, false, 1, 1, std::nullopt};  // bank 0 row 2, read (a conflict)
  const std::vector<CommandRecord> legal{
      {1, C::kActivate, 0, 1, 1},  {9, C::kActivate, 1, 4, 3},  {13, C::kRead, 0, 1, 1}, {15, C::kRead, 0, 1, 1},
      {21, C::kRead, 1, 4, 3},     {28, C::kWrite, 0, 1, 2},    {48, C::kPrecharge, 0, 1, 4},
      {58, C::kActivate, 0, 2, 4}, {70, C::kRead, 0, 2, 4},
  };
  const ProtocolReport ok = check_gddr3_log(t, legal, reqs);
  ASSERT_TRUE(ok.ok()) << ok.summary();
  EXPECT_EQ(ok.binding[2], (std::set<std::string>{"tRCD"}));
  EXPECT_EQ(ok.binding[5], (std::set<std::string>{"tRTW"}));   // 21 + 7
  EXPECT_EQ(ok.binding[6], (std::set<std::string>{"tWR"}));    // 28 + 20
  EXPECT_EQ(ok.binding[7], (std::set<std::string>{"tRP"}));

  const auto broken = [&](std::size_t entry, Cycle cycle, const std::string& name) {
    std::vector<CommandRecord> log = legal;
    log[entry].cycle = cycle;
    const ProtocolReport r = check_gddr3_log(t, log, reqs);
    bool named = false;
    for (const std::string& v : r.violations) named = named || v.find(name) != std::string::npos;
    EXPECT_TRUE(named) << "entry " << entry << " at " << cycle << " should break " << name << "; got:\n" << r.summary();
  };
  broken(1, 8, "tRRD");
  broken(2, 12, "tRCD");
  broken(3, 14, "tCCD");
  broken(5, 27, "tRTW");
  broken(6, 47, "tWR");
  broken(7, 57, "tRP");
  broken(8, 69, "tRCD");
  // tRAS, tRTP, tWTR and tRC on logs of their own.
  const ProtocolReport ras = check_gddr3_log(t, {{1, C::kActivate, 0, 1, 1}, {25, C::kPrecharge, 0, 1, 4}}, {});
  EXPECT_NE(ras.summary().find("tRAS"), std::string::npos) << ras.summary();
  const ProtocolReport rtp = check_gddr3_log(
      t, {{1, C::kActivate, 0, 1, 1}, {30, C::kRead, 0, 1, 1}, {32, C::kRead, 0, 1, 1}, {33, C::kPrecharge, 0, 1, 4}},
      {{1, reqs[1]}});
  EXPECT_NE(rtp.summary().find("tRTP"), std::string::npos) << rtp.summary();
  const ProtocolReport wtr = check_gddr3_log(
      t, {{1, C::kActivate, 0, 1, 1}, {5, C::kWrite, 0, 1, 2}, {19, C::kRead, 0, 1, 3}},
      {{2, reqs[2]}, {3, {0, 1, false, 1, 1, std::nullopt}}});
  EXPECT_NE(wtr.summary().find("tWTR"), std::string::npos) << wtr.summary();
  Gddr3Table long_rc = t;
  long_rc.tRC = 45;
  const ProtocolReport rc = check_gddr3_log(
      long_rc, {{1, C::kActivate, 0, 1, 0}, {26, C::kPrecharge, 0, 1, 0}, {45, C::kActivate, 0, 2, 0}}, {});
  EXPECT_NE(rc.summary().find("tRC"), std::string::npos) << rc.summary();
  // A completion that does not land CL + burst after the last RD, and a missing column.
  std::map<std::uint64_t, CheckedRequest> late = reqs;
  late[3].completed = 21 + 10 + 2 + 1;
  late[4].atoms = 2;
  const ProtocolReport c = check_gddr3_log(t, legal, late);
  EXPECT_NE(c.summary().find("request 3: completed at 34, its data lands at 33"), std::string::npos) << c.summary();
  EXPECT_NE(c.summary().find("request 4: 1 column commands, needs 2"), std::string::npos) << c.summary();
}

// Closed bank, 64 B: ACT at the arrival edge (1), RD tRCD later, the second RD tCCD after,
// data CL + burst after the last RD.
TEST(Gddr3Protocol, ClosedBankReadBoundByTrcdTccdAndCl) {
  const LoggedRun r(one_channel(), {{0, 3, 17, 0, 64, false}});
  EXPECT_PROTOCOL_OK(r);
  r.expect_cycles({{C::kActivate, {1}}, {C::kRead, {13, 15}}});
  EXPECT_EQ(r.done(0), 27u);  // 15 + CL 10 + burst 2
  EXPECT_TRUE(r.binding(C::kRead, 0).count("tRCD"));
  EXPECT_TRUE(r.binding(C::kRead, 1).count("tCCD"));
}

TEST(Gddr3Protocol, SecondBankActivatesTrrdAfterTheFirst) {
  const LoggedRun r(one_channel(), {{0, 0, 1, 0, 32, false}, {0, 1, 1, 0, 32, false}});
  EXPECT_PROTOCOL_OK(r);
  r.expect_cycles({{C::kActivate, {1, 9}}});
  r.expect_bound({{C::kActivate, 1, {"tRRD"}}});
}

// A row conflict right after a 64 B read: PRE when tRAS allows (26), ACT tRP later (36,
// which is also tRC: the preset's tRC = tRAS + tRP).
TEST(Gddr3Protocol, RowConflictBoundByTrasThenTrpAndTrc) {
  const LoggedRun r(one_channel(), {{0, 4, 1, 0, 64, false}, {0, 4, 2, 0, 64, false}});
  EXPECT_PROTOCOL_OK(r);
  r.expect_cycles({{C::kPrecharge, {26}}, {C::kActivate, {1, 36}}, {C::kRead, {13, 15, 48, 50}}});
  EXPECT_EQ(r.done(1), 62u);
  r.expect_bound({{C::kPrecharge, 0, {"tRAS"}}, {C::kActivate, 1, {"tRP", "tRC"}}});
}

TEST(Gddr3Protocol, LongerTrcBindsAloneOverTrp) {
  DramConfig cfg = one_channel();
  cfg.timing.tRC = 45;
  const LoggedRun r(cfg, {{0, 4, 1, 0, 64, false}, {0, 4, 2, 0, 64, false}});
  EXPECT_PROTOCOL_OK(r);
  r.expect_cycles({{C::kPrecharge, {26}}, {C::kActivate, {1, 46}}});
  r.expect_bound({{C::kActivate, 1, {"tRC"}}});
}

// A late row hit (visible at 41) reads at 41 and 43; the conflicting request's PRE then waits
// only tRTP = BL/2 = 2 after the last RD (tRAS passed long ago): 45, ACT at 55.
TEST(Gddr3Protocol, PrechargeAfterALateReadBoundByTrtp) {
  const LoggedRun r(one_channel(), {{0, 2, 5, 0, 64, false}, {40, 2, 5, 8, 64, false}, {40, 2, 6, 0, 64, false}});
  EXPECT_PROTOCOL_OK(r);
  r.expect_cycles({{C::kRead, {13, 15, 41, 43, 67, 69}}, {C::kPrecharge, {45}}, {C::kActivate, {1, 55}}});
  r.expect_bound({{C::kPrecharge, 0, {"tRTP"}}});
}

// WR to a closed bank: tRCD - (WL + 1) = 4 after ACT; its data lands WL + burst later (14);
// a RD behind it waits tWTR = WL + BL/2 + tCDLR = 15 (20).
TEST(Gddr3Protocol, WriteBoundByTrcdwrAndWlReadBehindItByTwtr) {
  const LoggedRun r(one_channel(), {{0, 0, 1, 0, 32, true}, {0, 0, 1, 4, 32, false}});
  EXPECT_PROTOCOL_OK(r);
  r.expect_cycles({{C::kWrite, {5}}, {C::kRead, {20}}});
  EXPECT_EQ(r.done(0), 14u);
  EXPECT_EQ(r.done(1), 32u);
  r.expect_bound({{C::kWrite, 0, {"tRCDWR"}}, {C::kRead, 0, {"tWTR"}}});
}

// RD, then WR to the same row tRTW = CL + BL/2 + 2 - WL = 7 later (20), then a conflict whose
// PRE waits tWTP = WL + BL/2 + tWR = 20 after the WR (40) and ACT tRP after it (50).
TEST(Gddr3Protocol, WriteAfterReadBoundByTrtwPrechargeByTwr) {
  const LoggedRun r(one_channel(), {{0, 0, 1, 0, 32, false}, {0, 0, 1, 4, 32, true}, {0, 0, 2, 0, 32, false}});
  EXPECT_PROTOCOL_OK(r);
  r.expect_cycles({{C::kRead, {13, 62}}, {C::kWrite, {20}}, {C::kPrecharge, {40}}, {C::kActivate, {1, 50}}});
  EXPECT_EQ(r.done(1), 29u);
  r.expect_bound({{C::kWrite, 0, {"tRTW"}}, {C::kPrecharge, 0, {"tWR"}}});
}

TEST(Gddr3Protocol, LongerTccdBindsAloneOverTheBurst) {
  DramConfig cfg = one_channel();
  cfg.timing.tCCD = 4;
  const LoggedRun r(cfg, {{0, 3, 17, 0, 64, false}});
  EXPECT_PROTOCOL_OK(r);
  r.expect_cycles({{C::kRead, {13, 17}}});
  EXPECT_EQ(r.done(0), 29u);
  r.expect_bound({{C::kRead, 1, {"tCCD"}}});
}

TEST(Gddr3Protocol, FifthActivateWaitsForTheFourActivateWindow) {
  DramConfig cfg = one_channel();
  cfg.timing.tFAW = 42;
  std::vector<Req> reqs;
  for (std::uint32_t b = 0; b < 5; ++b) reqs.push_back({0, b, 3, 0, 32, false});
  const LoggedRun r(cfg, reqs);
  EXPECT_PROTOCOL_OK(r);
  r.expect_cycles({{C::kActivate, {1, 9, 17, 25, 43}}});
  r.expect_bound({{C::kActivate, 4, {"tFAW"}}});
}

// Refresh every tREFI = 700, tRFC = 60. With nothing open when it is due, REF comes exactly
// at tREFI and the next ACT tRFC later.
TEST(Gddr3Protocol, IdleChannelRefreshesAtTrefi) {
  DramConfig cfg = one_channel();
  cfg.refresh = true;
  cfg.timing.tREFI = 700;
  cfg.timing.tRFC = 60;
  const LoggedRun r(cfg, {{750, 2, 3, 0, 32, false}});
  EXPECT_PROTOCOL_OK(r);
  r.expect_cycles({{C::kRefresh, {700}}, {C::kActivate, {760}}, {C::kRead, {772}}});
  r.expect_bound({{C::kRefresh, 0, {"tREFI"}}, {C::kActivate, 0, {"tRFC"}}});
}

// The first refresh finds bank 0 open: PRE at 700, REF tRP later (710); a request seen at 706
// activates tRFC after the REF (770). The second finds banks 0 and 5 open, bank 5 activated at
// 1391 for a request that has not read yet: bank 0 closes at 1400, bank 5 when tRAS allows
// (1416), REF when tRP after that and tRC after its ACT both allow (1426), and the request
// activates its row again tRFC later (1486).
TEST(Gddr3Protocol, RefreshClosesOpenBanksThenBlocksActivatesForTrfc) {
  DramConfig cfg = one_channel();
  cfg.refresh = true;
  cfg.timing.tREFI = 700;
  cfg.timing.tRFC = 60;
  const LoggedRun r(cfg, {{100, 0, 1, 0, 32, false}, {705, 0, 1, 0, 32, false}, {1390, 5, 9, 0, 32, false}});
  EXPECT_PROTOCOL_OK(r);
  r.expect_cycles({{C::kPrecharge, {700, 1400, 1416}},
                   {C::kRefresh, {710, 1426}},
                   {C::kActivate, {101, 770, 1391, 1486}},
                   {C::kRead, {113, 782, 1498}}});
  r.expect_bound({{C::kRefresh, 0, {"tRP"}},
                  {C::kRefresh, 1, {"tRP", "tRC"}},
                  {C::kPrecharge, 2, {"tRAS"}},
                  {C::kActivate, 1, {"tRFC"}},
                  {C::kActivate, 3, {"tRFC"}}});
}

// Mixed random traffic on one channel: reads and writes of 32-128 B to few rows per bank
// (hits and conflicts), arrivals in bursts and gaps, refresh on. Every command is legal, every
// request completes exactly when its data lands, and every constraint is the binding one for
// some command (a controller that waits a cycle too long somewhere fails that).
std::vector<Req> random_traffic(std::uint64_t seed, std::uint32_t banks, int n) {
  std::mt19937_64 rng(seed);
  std::vector<Req> reqs;
  Cycle at = 0;
  for (int i = 0; i < n; ++i) {
    at += rng() % 4 == 0 ? rng() % 40 : 0;  // bursts, then gaps
    const std::uint32_t bank = static_cast<std::uint32_t>(rng() % banks);
    const std::uint32_t row = static_cast<std::uint32_t>(rng() % 3);
    const std::uint32_t bytes = 32u << (rng() % 3);
    reqs.push_back({at, bank, row, static_cast<std::uint32_t>(rng() % 8) * 4, bytes, rng() % 10 < 3});
  }
  return reqs;
}

TEST(Gddr3Protocol, RandomMixedTrafficObeysAndReachesEveryConstraint) {
#ifdef NDEBUG
  const int n = 4000;
#else
  const int n = 1500;
#endif
  struct Variant {
    const char* name;
    DramConfig cfg;
  };
  std::vector<Variant> variants;
  DramConfig base = one_channel();
  base.refresh = true;
  base.timing.tREFI = 1000;  // above every variant's worst request path (DramConfig::validate)
  base.timing.tRFC = 60;
  variants.push_back({"default + refresh", base});
  DramConfig faw = base;
  faw.timing.tFAW = 42;
  faw.extra_latency = 3;
  variants.push_back({"tFAW 42, extra latency 3", faw});
  DramConfig odd = base;
  odd.timing.tCCD = 4;
  odd.timing.tRC = 45;
  odd.scheduler = "fcfs";
  variants.push_back({"tCCD 4, tRC 45, FCFS", odd});
  DramConfig wide = base;
  wide.timing.nbk = 16;
  wide.map = "RRRR.RRRRRRRR.RBBBBCCC.CCCSSSSS";
  variants.push_back({"16 banks", wide});
  for (const Variant& v : variants) {
    SCOPED_TRACE(v.name);
    const LoggedRun r(v.cfg, random_traffic(11, v.cfg.timing.nbk, n));
    EXPECT_PROTOCOL_OK(r);
    ASSERT_EQ(r.bench->driver.done_.size(), static_cast<std::size_t>(n));
    for (const auto& [id, answers] : r.bench->driver.answers_) ASSERT_EQ(answers, 1) << id;
    EXPECT_GT(r.of(DramCommand::kRefresh).size(), 3u);
    EXPECT_GT(r.bench->stats.value("dram.ch0.row_conflicts"), static_cast<std::uint64_t>(n / 10));
    EXPECT_GT(r.bench->stats.value("dram.ch0.row_hits"), static_cast<std::uint64_t>(n / 10));
    std::vector<std::string> expected{"tRCD", "tRCDWR", "tRP", "tRAS", "tRRD", "tCCD", "tRTP", "tWTR", "tRTW", "tWR",
                                      "tRFC"};
    if (v.cfg.timing.tFAW) expected.push_back("tFAW");
    if (v.cfg.timing.tRC > v.cfg.timing.tRAS + v.cfg.timing.tRP) expected.push_back("tRC");
    for (const std::string& name : expected)
      EXPECT_GT(r.report.binding_count.count(name) ? r.report.binding_count.at(name) : 0, 0u)
          << name << " never bound a command";
  }
}

}  // namespace
}  // namespace lvbrt::sim
