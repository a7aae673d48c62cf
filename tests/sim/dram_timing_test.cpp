// GDDR3 command timing against tni-simulator.md §1.4 and §5.4. Expected cycles are literal,
// worked out by hand from the document's table (tRCD 12, tRAS 25, tRP 10, tRC 35, CL 10,
// WL 7, BL 4 on a DDR bus) and its derived values (tRTW 7, tWTR 15, tWTP 20, tRCDWR 4,
// tRTP = BL/2 = 2), never from the simulator's DerivedTiming. dram_protocol_test.cpp replays
// the command logs through an independent checker.

#include <gtest/gtest.h>

#include "dram_driver.h"
#include "lvbrt/sim/dram/dram_timing.h"

namespace lvbrt::sim {
namespace {

using testing::addr_of;
using testing::DramBench;
using testing::one_channel;
using Item = testing::DramDriver::Item;

TEST(DramTiming, DerivedValuesAreTheDocuments) {
  const DramConfig c;
  const DerivedTiming d = derive_timing(c.timing, c.burst_length, c.data_command_ratio, c.bus_bytes_per_chip,
                                        c.chips_per_channel);
  // tni-simulator.md §1.4: "tRTW = CL + BL/2 + 2 - WL = 7; tWTR = WL + BL/2 + tCDLR = 15;
  // tWTP = WL + BL/2 + tWR = 20; tRCDWR = tRCD - (WL + 1) = 4; atom = 32 B"; RTP = BL/2.
  EXPECT_EQ(d.tRTW, 7u);
  EXPECT_EQ(d.tWTR, 15u);
  EXPECT_EQ(d.tWTP, 20u);
  EXPECT_EQ(d.tRCDWR, 4u);
  EXPECT_EQ(d.tRTP, 2u);
  EXPECT_EQ(d.atom_bytes, 32u);
  EXPECT_EQ(d.burst_cycles, 2u);
  EXPECT_EQ(d.col_to_col, 2u);
  EXPECT_DOUBLE_EQ(c.peak_bytes_per_cycle(), 16.0);  // "32 B per tCCD = 16 B per DRAM cycle"
  EXPECT_EQ(c.timing.tRC, c.timing.tRAS + c.timing.tRP) << "the preset's tRC is tRAS + tRP";
  // Another table: the formulas, not the preset's numbers (CL 12, WL 5, tCDLR 3, tWR 9,
  // tRCD 4 < WL + 1, BL 8).
  DramTiming t = c.timing;
  t.CL = 12;
  t.WL = 5;
  t.tCDLR = 3;
  t.tWR = 9;
  t.tRCD = 4;
  const DerivedTiming e = derive_timing(t, 8, 2, 4, 2);
  EXPECT_EQ(e.tRTW, 13u);   // 12 + 4 + 2 - 5
  EXPECT_EQ(e.tWTR, 12u);   // 5 + 4 + 3
  EXPECT_EQ(e.tWTP, 18u);   // 5 + 4 + 9
  EXPECT_EQ(e.tRCDWR, 0u);  // 4 - 6 clamps at 0
  EXPECT_EQ(e.tRTP, 4u);
  EXPECT_EQ(e.atom_bytes, 64u);
  EXPECT_EQ(e.burst_cycles, 4u);
  EXPECT_EQ(e.col_to_col, 4u);
}

TEST(DramTiming, ClosedBankReadIssuesTrcdAfterActivateAndCompletesClPlusBurstLater) {
  const DramConfig cfg = one_channel();
  const AddressMap map(1, cfg.channel_bit, cfg.map, cfg.timing.nbk);
  const std::map<std::uint32_t, std::vector<Cycle>> reads{{32, {13}}, {64, {13, 15}}, {128, {13, 15, 17, 19}}};
  for (const auto& [bytes, expected] : reads) {
    SCOPED_TRACE(bytes);
    DramBench b(cfg, {{0, addr_of(map, 3, 17), bytes, false}});
    b.run();
    const auto acts = b.commands(DramCommand::kActivate);
    const auto rds = b.commands(DramCommand::kRead);
    // Enqueued at cycle 0, visible at the next edge, and the bank is closed and idle: ACT at
    // 1, the first RD tRCD = 12 later, one every tCCD = 2, data CL + BL/2 = 12 after the last.
    ASSERT_EQ(acts.size(), 1u);
    EXPECT_EQ(acts[0].cycle, 1u);
    std::vector<Cycle> got;
    for (const auto& r : rds) got.push_back(r.cycle);
    EXPECT_EQ(got, expected);
    EXPECT_EQ(b.driver.done_.at(0), expected.back() + 12);
    EXPECT_EQ(b.driver.announced_at_.at(0), rds.back().cycle) << "announced at the last column command";
    EXPECT_EQ(b.engine.now(), b.dram.clock().ps(b.driver.done_.at(0))) << "the run lasts until the data lands";
    EXPECT_EQ(b.stats.value("dram.ch0.row_misses"), 1u);
    EXPECT_EQ(b.stats.value("dram.ch0.bytes"), bytes);
  }
}

TEST(DramTiming, RowHitNeedsNoActivate) {
  const DramConfig cfg = one_channel();
  const AddressMap map(1, cfg.channel_bit, cfg.map, cfg.timing.nbk);
  DramBench b(cfg, {{0, addr_of(map, 2, 5, 0), 64, false}, {0, addr_of(map, 2, 5, 8), 64, false}, {60, addr_of(map, 2, 5, 16), 32, false}});
  b.run();
  EXPECT_EQ(b.commands(DramCommand::kActivate).size(), 1u);
  EXPECT_EQ(b.commands(DramCommand::kPrecharge).size(), 0u);
  EXPECT_EQ(b.stats.value("dram.ch0.row_misses"), 1u);
  EXPECT_EQ(b.stats.value("dram.ch0.row_hits"), 2u);
  const auto rds = b.commands(DramCommand::kRead);
  ASSERT_EQ(rds.size(), 5u);
  // Back-to-back row hits tCCD = 2 apart; the late row hit, visible at 61 with the bank open,
  // reads at once and its data lands CL + BL/2 = 12 later.
  const std::vector<Cycle> expected{13, 15, 17, 19, 61};
  for (std::size_t i = 0; i < rds.size(); ++i) EXPECT_EQ(rds[i].cycle, expected[i]) << "RD " << i;
  EXPECT_EQ(b.driver.done_.at(2), 73u);
}

TEST(DramTiming, RowConflictWaitsForTrasThenTrp) {
  const DramConfig cfg = one_channel();
  const AddressMap map(1, cfg.channel_bit, cfg.map, cfg.timing.nbk);
  DramBench b(cfg, {{0, addr_of(map, 4, 1), 64, false}, {0, addr_of(map, 4, 2), 64, false}});
  b.run();
  const auto acts = b.commands(DramCommand::kActivate);
  const auto pres = b.commands(DramCommand::kPrecharge);
  const auto rds = b.commands(DramCommand::kRead);
  ASSERT_EQ(acts.size(), 2u);
  ASSERT_EQ(pres.size(), 1u);
  ASSERT_EQ(rds.size(), 4u);
  // PRE when tRAS = 25 after the ACT at 1 allows (tRTP = 2 after the RD at 15 allows 17); ACT
  // of row 2 tRP = 10 later, which is also tRC = 35 after the first.
  EXPECT_EQ(acts[0].cycle, 1u);
  EXPECT_EQ(pres[0].cycle, 26u);
  EXPECT_EQ(acts[1].cycle, 36u);
  EXPECT_EQ(acts[1].row, 2u);
  EXPECT_EQ(rds[2].cycle, 48u);
  EXPECT_EQ(b.stats.value("dram.ch0.row_conflicts"), 1u);
}

TEST(DramTiming, ActivatesRespectTrrdAcrossBanksAndTrcWithinABank) {
  const DramConfig cfg = one_channel();
  const AddressMap map(1, cfg.channel_bit, cfg.map, cfg.timing.nbk);
  std::vector<Item> items;
  for (std::uint32_t i = 0; i < 64; ++i) items.push_back({0, addr_of(map, i % cfg.timing.nbk, 10 + i), 64, false});
  DramBench b(cfg, items);
  b.run();
  const auto acts = b.commands(DramCommand::kActivate);
  ASSERT_EQ(acts.size(), items.size());
  std::map<std::uint32_t, Cycle> last_in_bank;
  for (std::size_t i = 0; i < acts.size(); ++i) {
    if (i > 0) {
      EXPECT_GE(acts[i].cycle, acts[i - 1].cycle + cfg.timing.tRRD) << "ACT " << i;
    }
    if (auto it = last_in_bank.find(acts[i].bank); it != last_in_bank.end()) {
      EXPECT_GE(acts[i].cycle, it->second + cfg.timing.tRC) << "bank " << acts[i].bank;
    }
    last_in_bank[acts[i].bank] = acts[i].cycle;
  }
  // With every bank ready, the first ACTs are exactly tRRD apart (column commands fall on
  // other cycles: tRCD and the tCCD steps are not multiples of tRRD here).
  EXPECT_EQ(acts[1].cycle - acts[0].cycle, cfg.timing.tRRD);
}

TEST(DramTiming, FourActivateWindowWhenEnabled) {
  DramConfig cfg = one_channel();
  cfg.timing.tFAW = 4 * cfg.timing.tRRD + 10;
  const AddressMap map(1, cfg.channel_bit, cfg.map, cfg.timing.nbk);
  std::vector<Item> items;
  for (std::uint32_t i = 0; i < 32; ++i) items.push_back({0, addr_of(map, i % cfg.timing.nbk, 3 + i), 32, false});
  DramBench b(cfg, items);
  b.run();
  const auto acts = b.commands(DramCommand::kActivate);
  ASSERT_EQ(acts.size(), items.size());
  for (std::size_t i = 4; i < acts.size(); ++i) EXPECT_GE(acts[i].cycle, acts[i - 4].cycle + cfg.timing.tFAW);
  EXPECT_EQ(acts[4].cycle, acts[0].cycle + cfg.timing.tFAW) << "the window, not tRRD, limits the fifth ACT";
}

TEST(DramTiming, FrFcfsServesOpenRowFirstFcfsKeepsArrivalOrder) {
  const DramConfig base = one_channel();
  const AddressMap map(1, base.channel_bit, base.map, base.timing.nbk);
  // [A, B, A'] to one bank: A and A' share a row, B is another row.
  const std::vector<Item> items{{0, addr_of(map, 1, 7, 0), 64, false}, {0, addr_of(map, 1, 9, 0), 64, false},
                                {0, addr_of(map, 1, 7, 4), 64, false}};
  for (const char* sched : {"frfcfs", "fcfs"}) {
    DramConfig cfg = base;
    cfg.scheduler = sched;
    DramBench b(cfg, items);
    b.run();
    const std::vector<std::uint64_t> expected =
        std::string(sched) == "frfcfs" ? std::vector<std::uint64_t>{0, 2, 1} : std::vector<std::uint64_t>{0, 1, 2};
    EXPECT_EQ(b.driver.order_, expected) << sched;
    EXPECT_EQ(b.commands(DramCommand::kActivate).size(), std::string(sched) == "frfcfs" ? 2u : 3u) << sched;
  }
}

// [A, B] to bank 1 (two rows), C to bank 2. FR-FCFS starts C on its idle bank at once; FCFS
// starts nothing before the channel's oldest waiting request, so C waits until B has started,
// which is when A's last column command frees bank 1.
TEST(DramTiming, FcfsStartsNoBankBeforeTheChannelsOldestRequest) {
  const DramConfig base = one_channel();
  const AddressMap map(1, base.channel_bit, base.map, base.timing.nbk);
  const std::vector<Item> items{{0, addr_of(map, 1, 7, 0), 64, false}, {0, addr_of(map, 1, 9, 0), 64, false},
                                {0, addr_of(map, 2, 3, 0), 64, false}};
  for (const char* sched : {"frfcfs", "fcfs"}) {
    DramConfig cfg = base;
    cfg.scheduler = sched;
    DramBench b(cfg, items);
    b.run();
    const auto acts = b.commands(DramCommand::kActivate);
    const auto reads = b.commands(DramCommand::kRead);
    ASSERT_EQ(acts.size(), 3u) << sched;
    ASSERT_GE(reads.size(), 2u) << sched;
    const CommandRecord& act_c = acts[1].bank == 2 ? acts[1] : acts[2];
    ASSERT_EQ(act_c.bank, 2u) << sched;
    const Cycle last_read_a = reads[1].cycle;  // A's two atoms come first under both
    ASSERT_EQ(reads[1].id, 0u) << sched;
    if (std::string(sched) == "frfcfs")
      EXPECT_EQ(act_c.cycle, acts[0].cycle + cfg.timing.tRRD) << "C's bank activates as soon as tRRD allows";
    else
      EXPECT_GT(act_c.cycle, last_read_a) << "C waits for B, which waits for A's bank";
  }
}

TEST(DramTiming, WriteTurnaroundsFollowDerivedValues) {
  const DramConfig cfg = one_channel();
  const AddressMap map(1, cfg.channel_bit, cfg.map, cfg.timing.nbk);
  // WR to a closed bank, a RD to the same row, then a RD to another row of that bank.
  DramBench b(cfg, {{0, addr_of(map, 0, 1, 0), 32, true}, {0, addr_of(map, 0, 1, 4), 32, false}, {0, addr_of(map, 0, 2, 0), 32, false}});
  b.run();
  const auto acts = b.commands(DramCommand::kActivate);
  const auto wrs = b.commands(DramCommand::kWrite);
  const auto rds = b.commands(DramCommand::kRead);
  const auto pres = b.commands(DramCommand::kPrecharge);
  ASSERT_EQ(wrs.size(), 1u);
  ASSERT_EQ(rds.size(), 2u);
  ASSERT_EQ(pres.size(), 1u);
  // WR tRCDWR = 4 after the ACT at 1; RD tWTR = 15 after the WR (tRCD allows 13); PRE when
  // tRAS allows (26; tWTP = 20 after the WR gives 25, tRTP after the RD 22); write data lands
  // WL + BL/2 = 9 after the WR.
  EXPECT_EQ(wrs[0].cycle, 5u);
  EXPECT_EQ(rds[0].cycle, 20u);
  EXPECT_EQ(pres[0].cycle, 26u);
  EXPECT_EQ(b.driver.done_.at(0), 14u);
  EXPECT_EQ(b.driver.announced_at_.at(0), wrs[0].cycle);
}

TEST(DramTiming, RefreshClosesBanksAndBlocksForTrfc) {
  DramConfig cfg = one_channel();
  cfg.refresh = true;
  cfg.timing.tREFI = 700;  // the shortest interval validate() accepts with tRFC 60 is 487
  cfg.timing.tRFC = 60;
  const AddressMap map(1, cfg.channel_bit, cfg.map, cfg.timing.nbk);
  std::vector<Item> items;
  for (std::uint32_t i = 0; i < 600; ++i) items.push_back({0, addr_of(map, (i / 4) % 8, i / 32, i % 32), 64, false});
  DramBench b(cfg, items);
  b.run();
  const auto refs = b.commands(DramCommand::kRefresh);
  ASSERT_GE(refs.size(), 2u);
  EXPECT_GE(refs[0].cycle, cfg.timing.tREFI);
  std::vector<bool> open(cfg.timing.nbk, false);
  std::size_t ref_i = 0;
  for (const CommandRecord& c : b.log) {
    if (c.command == DramCommand::kActivate) open[c.bank] = true;
    if (c.command == DramCommand::kPrecharge) open[c.bank] = false;
    if (c.command == DramCommand::kRefresh) {
      for (bool o : open) EXPECT_FALSE(o) << "REF at " << c.cycle << " with a bank open";
      ++ref_i;
    }
    if (c.command == DramCommand::kActivate && ref_i > 0) {
      EXPECT_GE(c.cycle, refs[ref_i - 1].cycle + cfg.timing.tRFC);
    }
  }
  for (const auto& [id, n] : b.driver.answers_) EXPECT_EQ(n, 1) << id;
  EXPECT_EQ(b.driver.answers_.size(), items.size());
}

}  // namespace
}  // namespace lvbrt::sim
