// The ray accumulation buffer (L1 MSHR file) and L2 MSHRs (tni-simulator.md §5.3).

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <ostream>

#include "lvbrt/sim/cache/l1_cache.h"
#include "lvbrt/sim/core/engine.h"
#include "lvbrt/sim/memsys/trace_replay.h"

namespace lvbrt::sim {
namespace {

// Stands in for the L2: records line requests and answers each `delay` cycles later.
class FakeLower final : public Component {
 public:
  FakeLower(L1Cache& l1, Cycle delay) : Component("lower", l1.clock()), l1_(l1), delay_(delay) {
    l1.requests().set_consumer(this);
  }
  void tick(Cycle now) override {
    while (l1_.requests().ready(now)) {
      const std::uint64_t line = l1_.requests().pop();
      requests.push_back({now, line});
      l1_.fills().push_ready(now + delay_, line);
    }
  }
  Cycle next_active() const override { return l1_.requests().next_ready(); }
  bool busy() const override { return false; }
  void dump(std::ostream& os) const override { os << requests.size() << " requests"; }
  std::vector<std::pair<Cycle, std::uint64_t>> requests;

 private:
  L1Cache& l1_;
  Cycle delay_;
};

// Stands in for a unit: issues scripted (cycle, addr) lookups, waits for retry notices after
// a Stall, and records every answer.
// With `ticks_l1` it is the L1's owner (L1Cache::set_owner) and ticks it through catch_up.
class Owner final : public Component {
 public:
  Owner(L1Cache& l1, std::vector<std::pair<Cycle, std::uint64_t>> script, bool ticks_l1 = false)
      : Component("owner", l1.clock()), l1_(l1), script_(std::move(script)), ticks_l1_(ticks_l1) {
    l1.responses().set_consumer(this);
    l1.retries().set_consumer(this);
    if (ticks_l1) l1.set_owner(*this, 0);
  }
  void tick(Cycle now) override {
    now_ = now;
    if (ticks_l1_) l1_.catch_up(now);
    while (l1_.retries().ready(now)) l1_.retries().pop(), blocked_ = false, ++retries;
    // One answer per cycle: the head run's tokens in the cycles after it was taken.
    auto& q = l1_.responses();
    if (run_.count == 0 && q.ready(now)) run_ = q.pop();
    if (run_.count != 0) {
      const std::uint32_t t = run_.token++;
      --run_.count;
      ++answers[t], answer_cycle[t] = now;
      return;
    }
    if (blocked_ || next_ == script_.size() || script_[next_].first > now) return;
    const AccessResult r = l1_.access(script_[next_].second, static_cast<std::uint32_t>(next_), now);
    results.push_back(r);
    if (r == AccessResult::kStall) {
      blocked_ = true;
      return;
    }
    if (r == AccessResult::kHit) ++answers[static_cast<std::uint32_t>(next_)], answer_cycle[static_cast<std::uint32_t>(next_)] = now;
    ++next_;
  }
  void on_input(std::uint32_t, Cycle fill) override { wake(fill + 1); }  // the L1's fills (ticks_l1)
  Cycle next_active() const override {
    if (run_.count != 0) return now_ + 1;
    Cycle n = std::min(l1_.responses().next_ready(), l1_.retries().next_ready());
    if (!blocked_ && next_ < script_.size()) n = std::min(n, std::max(script_[next_].first, now_ + 1));
    return ticks_l1_ ? std::min(n, l1_.owner_visit()) : n;
  }
  bool busy() const override { return answers.size() < script_.size(); }
  void dump(std::ostream& os) const override { os << answers.size() << " answered"; }
  std::map<std::uint32_t, int> answers;
  std::map<std::uint32_t, Cycle> answer_cycle;
  std::vector<AccessResult> results;
  int retries = 0;

 private:
  L1Cache& l1_;
  std::vector<std::pair<Cycle, std::uint64_t>> script_;
  std::size_t next_ = 0;
  ParkedRun run_{0, 0, 0};  // the run being answered; count: its tokens left
  bool blocked_ = false;
  Cycle now_ = 0;
  bool ticks_l1_;
};

struct Rig {
  StatsRegistry stats;
  L1Cache l1;
  FakeLower lower;
  Owner owner;
  Engine engine;
  Rig(L1Config cfg, Cycle delay, std::vector<std::pair<Cycle, std::uint64_t>> script)
      : l1("l1", ClockDomain(1000), cfg, CacheCounters::registered(stats, "l1.t")), lower(l1, delay), owner(l1, std::move(script)) {
    engine.add(owner);
    engine.add(l1);
    engine.add(lower);
  }
  std::uint64_t n(const char* k) const { return stats.value(std::string("l1.t.") + k); }
};

L1Config small_l1(std::uint32_t rows, std::uint32_t per_row) {
  L1Config c;
  c.geometry = {1024, 2, 64, 0, 1};
  c.rab_rows = rows;
  c.rays_per_row = per_row;
  return c;
}

TEST(Rab, TwoMissesToOneLineMakeOneRequestAndOneMergedMiss) {
  const Cycle delay = 20;
  Rig r(small_l1(4, 4), delay, {{0, 0x1000}, {1, 0x1008}});
  r.engine.run_until_idle();
  ASSERT_EQ(r.lower.requests.size(), 1u);
  EXPECT_EQ(r.lower.requests[0].second, 0x1000u / 64);
  EXPECT_EQ(r.n("misses"), 1u);
  EXPECT_EQ(r.n("merged_misses"), 1u);
  EXPECT_EQ(r.n("accesses"), 2u);
  // Request reaches the lower level after the hop (1), the fill is visible `delay` later,
  // the row replays one requester per cycle, each answer visible one cycle after replay.
  const Cycle fill = r.lower.requests[0].first + delay;
  EXPECT_EQ(r.owner.answer_cycle.at(0), fill + 1);
  EXPECT_EQ(r.owner.answer_cycle.at(1), fill + 2);
  for (const auto& [t, k] : r.owner.answers) EXPECT_EQ(k, 1) << t;
  EXPECT_EQ(r.l1.rows_in_use(), 0u);
  EXPECT_FALSE(r.l1.busy());
}

TEST(Rab, FullRowStallsAndEveryParkedRequesterIsAnsweredOnce) {
  const std::uint32_t per_row = 3;
  std::vector<std::pair<Cycle, std::uint64_t>> script;
  for (std::uint32_t i = 0; i < per_row + 2; ++i) script.push_back({i, 0x4000 + 4 * i});
  Rig r(small_l1(4, per_row), 30, script);
  r.engine.run_until_idle();
  EXPECT_EQ(r.lower.requests.size(), 1u);
  EXPECT_EQ(r.n("misses"), 1u);
  EXPECT_EQ(r.n("merged_misses"), per_row - 1);
  EXPECT_EQ(r.n("stalls"), 1u) << "the owner waits for the retry notice instead of polling";
  EXPECT_EQ(r.owner.retries, 1);
  EXPECT_GT(r.n("stall_cycles"), 0u);
  // After the fill the refused lookup and the last one hit.
  EXPECT_EQ(r.n("hits"), 2u);
  EXPECT_EQ(r.n("replays"), per_row);
  ASSERT_EQ(r.owner.answers.size(), script.size());
  for (const auto& [t, k] : r.owner.answers) EXPECT_EQ(k, 1) << t;
  EXPECT_EQ(r.l1.rows_in_use(), 0u);
}

TEST(Rab, NoFreeRowStallsUntilOneDrains) {
  const std::uint32_t rows = 2;
  std::vector<std::pair<Cycle, std::uint64_t>> script;
  for (std::uint32_t i = 0; i <= rows; ++i) script.push_back({i, 0x10000 + 64 * 1024 * i});
  Rig r(small_l1(rows, 4), 25, script);
  r.engine.run_until_idle();
  EXPECT_EQ(r.n("stalls"), 1u);
  EXPECT_EQ(r.n("misses"), rows + 1);
  EXPECT_EQ(r.lower.requests.size(), rows + 1);
  // The third line's request can only leave after the first row was freed: its fill lands at
  // first request + delay, the row replays and frees in that cycle, the owner retries next.
  EXPECT_GE(r.lower.requests[rows].first, r.lower.requests[0].first + 25);
  for (const auto& [t, k] : r.owner.answers) EXPECT_EQ(k, 1) << t;
}

// The front end joins the lookups that follow a miss of the same line in one call; it must
// leave the cache exactly as the single lookups do (counters, room, replayed tokens).
TEST(Rab, JoiningTheMissedRowInOneCallEqualsSingleLookups) {
  const std::uint32_t per_row = 5;
  const std::uint64_t addr = 0x2000, line = addr / 64;
  StatsRegistry stats;
  L1Cache single("single", ClockDomain(1000), small_l1(4, per_row), CacheCounters::registered(stats, "l1.a"));
  L1Cache joined("joined", ClockDomain(1000), small_l1(4, per_row), CacheCounters::registered(stats, "l1.b"));
  for (L1Cache* l1 : {&single, &joined}) ASSERT_EQ(l1->access(addr, 0, 0), AccessResult::kMiss);
  EXPECT_EQ(joined.missed_row_room(), per_row - 1);
  EXPECT_EQ(joined.line_of(addr + 8), line);
  for (std::uint32_t t = 1; t <= 2; ++t) EXPECT_EQ(single.access(addr + 8 * t, t, t), AccessResult::kMergedMiss);
  joined.join_missed_row(1, 1, 2);
  EXPECT_EQ(joined.missed_row_room(), per_row - 3);
  // The rest through access() on both, up to the Stall of a full row.
  for (L1Cache* l1 : {&single, &joined}) {
    for (std::uint32_t t = 3; t < per_row; ++t) EXPECT_EQ(l1->access(addr + 8 * t, t, t), AccessResult::kMergedMiss);
    EXPECT_EQ(l1->access(addr, per_row, per_row), AccessResult::kStall);
  }
  for (const char* k : {"accesses", "misses", "merged_misses", "stalls"})
    EXPECT_EQ(stats.value(std::string("l1.a.") + k), stats.value(std::string("l1.b.") + k)) << k;
  // The fill replays the same tokens at the same cycles.
  for (L1Cache* l1 : {&single, &joined}) {
    l1->fills().push_ready(30, line);
    l1->tick(30);
  }
  // Tokens 0 .. per_row - 1, looked up in cycles 0 .., are one run in both.
  for (L1Cache* l1 : {&single, &joined}) {
    ASSERT_EQ(l1->responses().size(), 1u);
    EXPECT_EQ(l1->responses().next_ready(), 31u);
    const ParkedRun run = l1->responses().pop();
    EXPECT_EQ(run.token, 0u);
    EXPECT_EQ(run.count, per_row);
    EXPECT_EQ(run.parked, 0u);
  }
}

// A lookup of a line whose row is replaying, after the line was evicted again: it joins that
// row (MergedMiss, no new request) and is replayed right behind the row's last waiter, which
// moves the row's end and so the start of the next filled row. One set of two ways: lines
// A, B, C; A's row of four replays from cycle 10 (answers 11..14), B and C fill at 11 and 12,
// and C evicts A (the least recently used) while A's row still replays.
TEST(Rab, JoiningTheReplayingRowOfAnEvictedLineGoesBehindItsLastWaiter) {
  L1Config cfg = small_l1(4, 5);  // room for the joining fifth requester
  cfg.geometry = {128, 2, 64, 0, 1};
  StatsRegistry stats;
  L1Cache l1("l1", ClockDomain(1000), cfg, CacheCounters::registered(stats, "l1.t"));
  const std::uint64_t a = 0x1000, b = 0x2000, c = 0x3000;
  for (std::uint32_t t = 0; t < 4; ++t) ASSERT_EQ(l1.access(a + 8 * t, t, t), t == 0 ? AccessResult::kMiss : AccessResult::kMergedMiss);
  ASSERT_EQ(l1.access(b, 4, 4), AccessResult::kMiss);
  ASSERT_EQ(l1.access(c, 5, 5), AccessResult::kMiss);
  ASSERT_EQ(l1.requests().size(), 3u);
  l1.fills().push_ready(10, a / 64);
  l1.fills().push_ready(11, b / 64);
  l1.fills().push_ready(12, c / 64);
  for (Cycle now = 10; now <= 12; ++now) l1.tick(now);
  ASSERT_FALSE(l1.contains(a)) << "C evicted A";
  EXPECT_EQ(l1.access(a, 6, 12), AccessResult::kMergedMiss);
  EXPECT_EQ(l1.requests().size(), 3u) << "the join sends no request";
  for (Cycle now = 13; now <= 15; ++now) l1.tick(now);
  // Answers: A's row 11..14, the joined token at 15, then B's row at 16 (it starts at the
  // moved row end's next cycle, 15, its token a cycle later) and C's at 17.
  const std::vector<std::pair<Cycle, ParkedRun>> expected{
      {11, {0, 4, 0}}, {15, {6, 1, 12}}, {16, {4, 1, 4}}, {17, {5, 1, 5}}};
  for (const auto& [ready, run] : expected) {
    ASSERT_FALSE(l1.responses().empty());
    EXPECT_EQ(l1.responses().next_ready(), ready);
    const ParkedRun got = l1.responses().pop();
    EXPECT_EQ(got.token, run.token);
    EXPECT_EQ(got.count, run.count);
    EXPECT_EQ(got.parked, run.parked);
  }
  EXPECT_TRUE(l1.responses().empty());
  EXPECT_EQ(stats.value("l1.t.replays"), 7u);
  EXPECT_EQ(stats.value("l1.t.merged_misses"), 4u);
}

// An L1 ticked late by its owner (catch_up before each use, a visit at owner_visit()) must
// give what the engine's ticks give when the L1 ticks before its owner in each cycle: the
// same answers in the same cycles, the same requests below, the same counters. The script
// mixes hits, misses, merges, full rows (Stall, retry) and evictions of a tiny cache.
TEST(Rab, OwnerTickedL1EqualsEngineTickedL1) {
  std::vector<std::pair<Cycle, std::uint64_t>> script;
  std::uint64_t x = 12345;
  for (std::uint32_t i = 0; i < 400; ++i) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    script.push_back({i / 2 + (x >> 60), 64 * ((x >> 33) % 24) + 8 * ((x >> 20) % 8)});
  }
  std::sort(script.begin(), script.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  L1Config cfg = small_l1(3, 2);
  cfg.geometry = {256, 2, 64, 0, 1};  // two sets of two ways: lines are evicted often
  struct Run {
    StatsRegistry stats;
    L1Cache l1;
    FakeLower lower;
    Owner owner;
    Engine engine;
    Run(const L1Config& c, const std::vector<std::pair<Cycle, std::uint64_t>>& s, bool owner_ticks)
        : l1("l1", ClockDomain(1000), c, CacheCounters::registered(stats, "l1.t")), lower(l1, 17), owner(l1, s, owner_ticks) {
      if (owner_ticks) {
        engine.add(owner);
        engine.add_passive(l1);
      } else {
        engine.add(l1);
        engine.add(owner);
      }
      engine.add(lower);
      engine.run_until_idle();
    }
  };
  const Run by_engine(cfg, script, false), by_owner(cfg, script, true);
  ASSERT_EQ(by_engine.owner.answers.size(), script.size());
  EXPECT_GT(by_engine.stats.value("l1.t.stalls"), 0u);
  EXPECT_GT(by_engine.stats.value("l1.t.merged_misses"), 0u);
  EXPECT_GT(by_engine.stats.value("l1.t.hits"), 0u);
  EXPECT_EQ(by_owner.owner.answer_cycle, by_engine.owner.answer_cycle);
  EXPECT_EQ(by_owner.owner.answers, by_engine.owner.answers);
  EXPECT_EQ(by_owner.owner.results, by_engine.owner.results);
  EXPECT_EQ(by_owner.owner.retries, by_engine.owner.retries);
  EXPECT_EQ(by_owner.lower.requests, by_engine.lower.requests);
  EXPECT_EQ(by_owner.stats.to_json(), by_engine.stats.to_json());
  EXPECT_EQ(by_owner.l1.rows_in_use(), 0u);
}

TEST(L2Mshr, TwoL1sMissingOneLineShareOneDramRead) {
  MemoryConfig cfg;
  const std::vector<TraceEntry> trace{{0, 0, 0x12340}, {0, 1, 0x12348}, {5, 2, 0x12350}};
  MemorySystem system(cfg);
  TraceReplay replay(system, trace, ReplayOptions{0, true});
  system.engine().run([&] { return replay.done(); });
  const StatsRegistry& s = system.stats();
  EXPECT_EQ(s.value("l1.trv.misses"), 3u) << "three different L1s";
  EXPECT_EQ(s.value("l2.trv.misses"), 1u);
  EXPECT_EQ(s.value("l2.trv.merged_misses"), 2u);
  std::uint64_t reads = 0;
  for (std::uint32_t ch = 0; ch < cfg.dram.channels; ++ch) reads += s.value("dram.ch" + std::to_string(ch) + ".reads");
  EXPECT_EQ(reads, 1u);
  for (auto n : replay.answer_counts()) EXPECT_EQ(n, 1);
  EXPECT_TRUE(system.quiescent());
}

}  // namespace
}  // namespace lvbrt::sim
