// sim/dram: "room again" notices go to the clients that the freeing channel refused, to each
// of them once per refusal, and to no more of them than the channel has free slots.

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "lvbrt/sim/core/engine.h"
#include "lvbrt/sim/dram/dram.h"

namespace lvbrt::sim {
namespace {

// Records each notice and whether the channel it waits on has room at that moment.
class WaitingClient final : public MemoryClient {
 public:
  explicit WaitingClient(Dram& dram) : dram_(dram), id_(dram.add_client(*this)) {}
  void on_complete(std::uint64_t, Ps) override { ++completions; }
  void on_space(Ps t) override { notices.push_back({t, dram_.can_accept(watch, id_)}); }
  bool refused(std::uint64_t addr) {
    watch = addr;
    return !dram_.can_accept(addr, id_);
  }
  std::uint16_t id() const { return id_; }
  struct Notice {
    Ps t;
    bool room;
  };
  std::vector<Notice> notices;
  int completions = 0;
  std::uint64_t watch = 0;

 private:
  Dram& dram_;
  std::uint16_t id_;
};

// The first address after `from`, in 64-byte steps, that `ok` accepts.
template <class Ok>
std::uint64_t find_address(std::uint64_t from, Ok ok) {
  std::uint64_t a = from;
  while (!ok(a)) a += 64;
  return a;
}

TEST(DramSpace, AFreedSlotTellsOnlyTheClientsItsChannelRefused) {
  DramConfig cfg;
  cfg.channels = 2;
  cfg.sched_queue = 1;  // one request fills a channel
  StatsRegistry stats;
  Dram dram(cfg, ClockDomain::from_mhz(1000), stats);
  WaitingClient c0(dram), c1(dram);
  Engine engine;
  engine.add(dram);
  const AddressMap& map = dram.address_map();
  const std::uint64_t a0 = find_address(0, [&](std::uint64_t a) { return map.channel(a) == 0; });
  const std::uint64_t a1 = find_address(0, [&](std::uint64_t a) { return map.channel(a) == 1; });
  const DramLocation l0 = map.decode(a0);
  // Channel 0, a0's bank, another row: a row conflict once a0's row is open.
  const std::uint64_t conflict = find_address(a0, [&](std::uint64_t a) {
    const DramLocation l = map.decode(a);
    return l.channel == 0 && l.bank == l0.bank && l.row != l0.row;
  });

  // Refused twice while channel 0 is full: told once, when its slot frees, with room then.
  dram.enqueue({1, a0, 64, false, c0.id()}, 0);
  EXPECT_TRUE(c0.refused(a0));
  EXPECT_TRUE(c0.refused(a0 + 64 * 1024));
  engine.run_until_idle();
  ASSERT_EQ(c0.notices.size(), 1u);
  EXPECT_TRUE(c0.notices[0].room);

  // Channel 1 (bank closed: ACT, RD) frees before channel 0 (row conflict: PRE, ACT, RD).
  // c0, refused by channel 0, must not be told at channel 1's free, when it has no room yet.
  dram.enqueue({2, a1, 64, false, c1.id()}, engine.now());
  dram.enqueue({3, conflict, 64, false, c0.id()}, engine.now());
  EXPECT_TRUE(c0.refused(conflict));
  EXPECT_TRUE(c1.refused(a1));
  engine.run_until_idle();
  ASSERT_EQ(c1.notices.size(), 1u);
  ASSERT_EQ(c0.notices.size(), 2u);
  EXPECT_TRUE(c1.notices[0].room);
  EXPECT_TRUE(c0.notices[1].room);
  EXPECT_LT(c1.notices[0].t, c0.notices[1].t);
  EXPECT_EQ(c0.completions, 2);
  EXPECT_EQ(c1.completions, 1);
}

// One free slot tells one refused client, the lowest-numbered (clients retry in index order,
// so the others' retries in that cycle were bound to be refused); the rest stay registered
// and are told at the next frees, in index order, whatever order they were refused in.
TEST(DramSpace, AFreeTellsAsManyRefusedClientsAsItHasSlotsLowestFirst) {
  DramConfig cfg;
  cfg.channels = 1;
  cfg.sched_queue = 1;
  StatsRegistry stats;
  Dram dram(cfg, ClockDomain::from_mhz(1000), stats);
  WaitingClient filler(dram), c1(dram), c2(dram), c3(dram);
  Engine engine;
  engine.add(dram);
  dram.enqueue({1, 0, 64, false, filler.id()}, 0);
  EXPECT_TRUE(c3.refused(64));
  EXPECT_TRUE(c1.refused(128));
  EXPECT_TRUE(c2.refused(192));
  engine.run_until_idle();
  ASSERT_EQ(c1.notices.size(), 1u);
  EXPECT_TRUE(c1.notices[0].room);
  EXPECT_TRUE(c2.notices.empty());
  EXPECT_TRUE(c3.notices.empty());

  // c1 takes the slot; its free tells c2, and c2's tells c3.
  dram.enqueue({2, 128, 64, false, c1.id()}, engine.now());
  engine.run_until_idle();
  ASSERT_EQ(c2.notices.size(), 1u);
  EXPECT_TRUE(c2.notices[0].room);
  EXPECT_TRUE(c3.notices.empty());
  dram.enqueue({3, 192, 64, false, c2.id()}, engine.now());
  engine.run_until_idle();
  ASSERT_EQ(c3.notices.size(), 1u);
  EXPECT_TRUE(c3.notices[0].room);
  EXPECT_LT(c1.notices[0].t, c2.notices[0].t);
  EXPECT_LT(c2.notices[0].t, c3.notices[0].t);
  EXPECT_EQ(c1.notices.size() + c2.notices.size(), 2u);  // each told once
}

}  // namespace
}  // namespace lvbrt::sim
