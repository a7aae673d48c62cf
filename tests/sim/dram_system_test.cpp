// DRAM as a whole: address mapping, bandwidth against the peak, conservation, determinism.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <random>
#include <set>
#include <tuple>

#include "dram_driver.h"

namespace lvbrt::sim {
namespace {

using testing::addr_of;
using testing::DramBench;
using testing::one_channel;
using Item = testing::DramDriver::Item;

TEST(AddressMap, ChannelInterleaveAndFieldsMatchTheMask) {
  const DramConfig cfg;  // 8 channels, 256 B interleave
  const AddressMap m(cfg.channels, cfg.channel_bit, cfg.map, cfg.timing.nbk);
  EXPECT_EQ(m.bank_bits(), 3u);
  EXPECT_EQ(m.column_bits(), 6u);
  EXPECT_EQ(m.byte_bits(), 5u);
  const std::uint64_t chunk = std::uint64_t{1} << cfg.channel_bit;
  for (std::uint64_t a = 0; a < 64 * chunk; a += 32) {
    const DramLocation l = m.decode(a);
    EXPECT_EQ(l.channel, (a / chunk) % cfg.channels);
    // The channel's local address: channel bits squeezed out.
    const std::uint64_t local = (a / chunk / cfg.channels) * chunk + a % chunk;
    EXPECT_EQ(l.column, (local >> 5) & 63);
    EXPECT_EQ(l.bank, (local >> 11) & 7);
    EXPECT_EQ(l.row, local >> 14);
  }
  // One row per bank per channel is 2^(5+6) = 2 KB (tni-simulator.md §1.4).
  EXPECT_EQ(std::uint64_t{1} << (m.byte_bits() + m.column_bits()), 2048u);
  EXPECT_THROW(AddressMap(8, 8, "RRBBCCC", 8), std::invalid_argument);
  EXPECT_THROW(AddressMap(8, 8, "RRBBBXCCC", 8), std::invalid_argument);
}

TEST(AddressMap, NonPowerOfTwoChannelsIsABijection) {
  const AddressMap m(6, 8, "RRRR.RRRRRRRR.RRBBBCCC.CCCSSSSS", 8);
  std::set<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t, std::uint32_t>> seen;
  for (std::uint64_t a = 0; a < (1u << 22); a += 32) {
    const DramLocation l = m.decode(a);
    EXPECT_LT(l.channel, 6u);
    EXPECT_TRUE(seen.insert({l.channel, l.bank, l.row, l.column}).second) << a;
  }
}

// A map whose fields are split into several runs (decode's general path) and the default map
// (one run per field) both give each field the mask's bits in order, read bit by bit here.
TEST(AddressMap, FieldsGatherTheirMaskBitsInOrder) {
  for (const char* mask : {"RRRR.RRRBRRRR.RRBCCBCC.CCCSSSSS", "RRRR.RRRRRRRR.RRBBBCCC.CCCSSSSS", "RRRRRRBBCC0CCBSSCC"}) {
    SCOPED_TRACE(mask);
    const AddressMap m(4, 9, mask, 8);
    std::string bits;  // least significant first, without '.'
    for (const char* c = mask + std::strlen(mask); c != mask;)
      if (*--c != '.') bits += *c;
    std::mt19937_64 rng(7);
    for (int i = 0; i < 20000; ++i) {
      const std::uint64_t a = rng() % (std::uint64_t{1} << 36);
      const std::uint64_t local = ((a >> 9) / 4 << 9) | (a & 511);
      std::uint64_t row = 0, bank = 0, column = 0;
      int row_bit = 0, bank_bit = 0, column_bit = 0;
      for (std::size_t b = 0; b < 40; ++b) {
        const char f = b < bits.size() ? bits[b] : 'R';
        const std::uint64_t v = (local >> b) & 1;
        if (f == 'R') row |= v << row_bit++;
        if (f == 'B') bank |= v << bank_bit++;
        if (f == 'C') column |= v << column_bit++;
      }
      const DramLocation l = m.decode(a);
      ASSERT_EQ(l.channel, (a >> 9) % 4) << a;
      ASSERT_EQ(l.bank, bank) << a;
      ASSERT_EQ(l.column, column) << a;
      ASSERT_EQ(l.row, static_cast<std::uint32_t>(row)) << a;
    }
  }
}

// Bandwidth over a whole run in bytes per DRAM cycle.
double bytes_per_cycle(const DramBench& b) {
  return static_cast<double>(b.stats.value("dram.ch0.bytes")) /
         static_cast<double>(b.engine.now() / b.dram.clock().period_ps());
}

TEST(DramBandwidth, StreamingReachesNinetyPercentOfPeakRandomRowsFarLess) {
  const DramConfig cfg = one_channel();
  const AddressMap map(1, cfg.channel_bit, cfg.map, cfg.timing.nbk);
  const std::uint32_t line = 64, lines = 8192;
  std::vector<Item> stream, random;
  for (std::uint32_t i = 0; i < lines; ++i) stream.push_back({0, std::uint64_t{i} * line, line, false});
  std::mt19937_64 rng(7);
  for (std::uint32_t i = 0; i < lines; ++i)
    random.push_back({0, addr_of(map, static_cast<std::uint32_t>(rng() % 8), static_cast<std::uint32_t>(rng() % 4096),
                                 static_cast<std::uint32_t>(rng() % 32) * 2),
                      line, false});
  DramBench s(cfg, stream), r(cfg, random);
  s.run();
  r.run();
  const double peak = cfg.peak_bytes_per_cycle();
  const double sb = bytes_per_cycle(s), rb = bytes_per_cycle(r);
  std::printf("[ bandwidth ] peak %.1f B/cycle/channel; stream %.2f (%.1f%%), random rows %.2f (%.1f%%)\n", peak, sb,
              100 * sb / peak, rb, 100 * rb / peak);
  EXPECT_GE(sb, 0.9 * peak);
  // Random rows need one ACT per line, and ACTs are at least tRRD apart: at most one line
  // per tRRD cycles (and a conflict costs tRC per bank on top).
  const double act_bound = static_cast<double>(line) / cfg.timing.tRRD;
  EXPECT_LE(rb, act_bound * 1.001);
  EXPECT_LT(rb, 0.6 * sb);
  EXPECT_EQ(s.stats.value("dram.ch0.reads"), lines);
  EXPECT_GT(r.stats.value("dram.ch0.row_conflicts"), lines * 3 / 4);
}

// The MemoryPort order for early announcements: among one kind (reads or writes), calls come
// in order of completion cycle, equal cycles in channel order (what a delivery at completion
// gave), and each is made at the request's last column command, its fixed offset earlier.
void expect_announced_in_completion_order(const DramBench& b, const std::vector<Item>& items) {
  const DramConfig& cfg = b.dram.config();
  const Cycle burst = cfg.burst_length / cfg.data_command_ratio;  // BL beats, two per cycle (DDR)
  for (const bool write : {false, true}) {
    SCOPED_TRACE(write ? "writes" : "reads");
    std::pair<Cycle, std::uint32_t> last{0, 0};
    for (const std::uint64_t id : b.driver.order_) {
      if (items[id].write != write) continue;
      const std::pair<Cycle, std::uint32_t> at{b.driver.done_.at(id), b.dram.address_map().channel(items[id].addr)};
      EXPECT_LE(last, at) << id;
      last = at;
      EXPECT_EQ(b.driver.announced_at_.at(id) + (write ? cfg.timing.WL : cfg.timing.CL) + burst + cfg.extra_latency,
                at.first)
          << id;
    }
  }
}

// Random reads and writes over all channels: every request answered once, and ticking every
// channel every cycle gives the same commands, completions and statistics as idle skipping.
void expect_answered_once_and_skip_equals_no_skip(const DramConfig& cfg) {
  std::mt19937_64 rng(3);
  std::vector<Item> items;
  for (std::uint32_t i = 0; i < 3000; ++i)
    items.push_back({i / 4, (rng() % (1u << 24)) & ~std::uint64_t{63}, 64, (rng() % 5) == 0});
  DramBench skip(cfg, items, true), tick_all(cfg, items, false);
  skip.run();
  tick_all.run();
  EXPECT_EQ(skip.driver.answers_.size(), items.size());
  for (const auto& [id, n] : skip.driver.answers_) EXPECT_EQ(n, 1) << id;
  EXPECT_FALSE(skip.dram.busy());
  EXPECT_EQ(skip.driver.done_, tick_all.driver.done_);
  EXPECT_EQ(skip.driver.order_, tick_all.driver.order_);
  expect_announced_in_completion_order(skip, items);
  ASSERT_EQ(skip.log.size(), tick_all.log.size());
  for (std::size_t i = 0; i < skip.log.size(); ++i) {
    EXPECT_EQ(skip.log[i].cycle, tick_all.log[i].cycle) << i;
    EXPECT_EQ(skip.log[i].command, tick_all.log[i].command) << i;
  }
  EXPECT_EQ(skip.stats.to_json(), tick_all.stats.to_json());
  EXPECT_LT(skip.engine.ticks(), tick_all.engine.ticks()) << "idle skipping skips";
  std::set<std::uint32_t> banks;
  for (const CommandRecord& c : skip.log) banks.insert(c.bank);
  EXPECT_EQ(banks.size(), cfg.timing.nbk) << "channel 0 used every bank";
}

TEST(DramSystem, EveryRequestAnsweredOnceAndSkipEqualsNoSkip) {
  DramConfig cfg;  // all 8 channels
  cfg.sched_queue = 8;
  expect_answered_once_and_skip_equals_no_skip(cfg);
}

// The channel scans its banks in groups of eight (DramChannel::kBankGroup): fewer banks than
// a group and more than one group; with extra latency, which the announcements carry.
TEST(DramSystem, FourAndSixteenBanksAnsweredOnceAndSkipEqualsNoSkip) {
  for (const auto& [nbk, map] : {std::pair<std::uint32_t, const char*>{4, "RRRR.RRRRRRRR.RRRBBCCC.CCCSSSSS"},
                                 std::pair<std::uint32_t, const char*>{16, "RRRR.RRRRRRRR.RBBBBCCC.CCCSSSSS"}}) {
    DramConfig cfg;
    cfg.sched_queue = 8;
    cfg.timing.nbk = nbk;
    cfg.map = map;
    cfg.extra_latency = 7;
    SCOPED_TRACE(nbk);
    expect_answered_once_and_skip_equals_no_skip(cfg);
  }
}

TEST(DramSystem, ValidationNamesTheKey) {
  DramConfig c;
  c.scheduler = "lifo";
  EXPECT_EQ(c.validate(), "scheduler: unknown scheduler 'lifo' (known: frfcfs, fcfs)");
  c = DramConfig{};
  c.timing.nbk = 6;
  EXPECT_EQ(c.validate(), "timing.nbk: must be a power of two");
  c = DramConfig{};
  c.refresh = true;
  EXPECT_NE(c.validate().find("refresh"), std::string::npos);
  StatsRegistry stats;
  c = DramConfig{};
  c.map = "RRBB";
  EXPECT_THROW(Dram(c, ClockDomain(1000), stats), std::invalid_argument);
}

}  // namespace
}  // namespace lvbrt::sim
