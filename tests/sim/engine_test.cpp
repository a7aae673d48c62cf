// sim/core: clock domains, timed queues, idle skipping vs ticking every cycle, the watchdog.

#include <gtest/gtest.h>

#include <cstdint>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "lvbrt/sim/core/engine.h"
#include "lvbrt/sim/core/stats.h"
#include "lvbrt/sim/core/timed_queue.h"

namespace lvbrt::sim {
namespace {

TEST(Clock, PicosecondTimeBaseHandlesUnequalClocks) {
  const ClockDomain core = ClockDomain::from_mhz(1000), dram = ClockDomain::from_mhz(800);
  EXPECT_EQ(core.period_ps(), 1'000'000u / 1000);
  EXPECT_EQ(dram.period_ps(), 1'000'000u / 800);
  EXPECT_EQ(dram.ps(8), 8 * dram.period_ps());
  // An event at core cycle 11 (11 ns) is seen by the DRAM at its first edge after 11 ns.
  const Ps t = core.ps(11);
  EXPECT_EQ(dram.cycle_after(t), t / dram.period_ps() + 1);
  EXPECT_GT(dram.ps(dram.cycle_after(t)), t);
  EXPECT_LE(dram.ps(dram.cycle_after(t) - 1), t);
  EXPECT_EQ(dram.cycle_at_or_after(dram.ps(5)), 5u);
  EXPECT_EQ(dram.cycle_after(dram.ps(5)), 6u);
}

// cycle_after() divides by a multiply below 2^64 / period and by a division above: both must
// give floor(t / period) + 1, at the multiples of the period (where an off-by-one shows), at
// the switch-over and at pseudo-random times of every magnitude.
TEST(Clock, CycleAfterEqualsTheDivisionForEveryPeriodAndTime) {
  std::uint64_t x = 0x9e3779b97f4a7c15ull, mismatches = 0, checked = 0;
  const auto next = [&x] { return x ^= x << 13, x ^= x >> 7, x ^= x << 17; };
  for (const Ps period : {Ps{1}, Ps{2}, Ps{3}, Ps{7}, Ps{1000}, Ps{1250}, Ps{1429}, Ps{4096}, Ps{999'983}}) {
    const ClockDomain clock(period);
    std::vector<Ps> times;
    const Ps switch_over = ~Ps{0} / period;  // the largest t with t * period < 2^64
    for (Ps d = 0; d < 3; ++d) times.push_back(switch_over - d), times.push_back(switch_over + d);
    for (int i = 0; i < 20'000; ++i) {
      const Ps m = next() % (~Ps{0} / period);
      times.push_back(m * period), times.push_back(m * period - 1);  // around a multiple
      times.push_back(next() >> (next() % 64));                      // any magnitude
    }
    for (const Ps t : times) {
      if (t == kNeverPs) continue;
      ++checked;
      if (clock.cycle_after(t) != t / period + 1) ++mismatches;
    }
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_GT(checked, 500'000u);
  EXPECT_EQ(ClockDomain(1000).cycle_after(kNeverPs), kNever);
}

TEST(TimedQueue, EntryPushedAtTIsVisibleAtTPlusDelayAndCapacityIsBounded) {
  for (Cycle d : {1u, 3u, 10u}) {
    TimedQueue<int> q(2, d);
    q.push(5, 42);
    EXPECT_FALSE(q.ready(5 + d - 1));
    EXPECT_TRUE(q.ready(5 + d));
    EXPECT_EQ(q.next_ready(), 5 + d);
    q.push(6, 43);
    EXPECT_FALSE(q.can_push());
    EXPECT_EQ(q.pop(), 42);
    EXPECT_EQ(q.front(), 43);
    EXPECT_TRUE(q.can_push());
  }
}

// take_run pops what a consumer busy for f's answer with each entry takes without a gap: the
// head if it is ready, then each entry that is ready by its turn; it stops at the first one
// that is not (here the 4th, ready at 20 while its turn is 13) and leaves it queued, with the
// ring wrapped. An entry taking several cycles moves the next one's turn as far: entry 2
// (3 cycles from 11) makes entry 3's turn 14.
TEST(TimedQueue, TakeRunPopsTheEntriesReadyByTheirTurn) {
  TimedQueue<int> q(4, 1);
  q.push_ready(1, 0);
  EXPECT_EQ(q.pop(), 0);  // the run below starts one slot into the ring, so it wraps
  q.push_ready(10, 1);
  q.push_ready(10, 2);
  q.push_ready(12, 3);
  q.push_ready(20, 4);
  std::vector<std::pair<int, Cycle>> taken;
  const auto take = [&](int v, Cycle c) {
    taken.push_back({v, c});
    return Cycle{1};
  };
  EXPECT_EQ(q.take_run(9, take), 9u);  // head not ready: nothing taken
  EXPECT_TRUE(taken.empty());
  EXPECT_EQ(q.take_run(10, take), 13u);
  EXPECT_EQ(taken, (std::vector<std::pair<int, Cycle>>{{1, 10}, {2, 11}, {3, 12}}));
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q.front(), 4);
  EXPECT_EQ(q.next_ready(), 20u);

  TimedQueue<int> runs(4, 1);
  runs.push_ready(10, 1);
  runs.push_ready(10, 3);
  runs.push_ready(14, 1);
  runs.push_ready(16, 1);
  taken.clear();
  const auto take_cycles = [&](int v, Cycle c) {
    taken.push_back({v, c});
    return static_cast<Cycle>(v);
  };
  EXPECT_EQ(runs.take_run(10, take_cycles), 15u);
  EXPECT_EQ(taken, (std::vector<std::pair<int, Cycle>>{{1, 10}, {3, 11}, {1, 14}}));
  EXPECT_EQ(runs.next_ready(), 16u) << "ready one cycle after the run's end: left queued";
}

// Counts down bursts of work separated by idle gaps; forwards tokens to a sink through a
// queue. Its results must not depend on whether idle cycles are ticked.
class Pulser final : public Component {
 public:
  Pulser(ClockDomain c, TimedQueue<Cycle>& out) : Component("pulser", c), out_(out) {}
  void tick(Cycle now) override {
    now_ = now;
    if (sent >= 40 || now < next_) return;  // idle tick: nothing changes
    out_.push(now, now);
    ++sent;
    note_progress();
    next_ = now + (sent % 5 == 0 ? 97 : 3);
  }
  Cycle next_active() const override { return sent < 40 ? next_ : kNever; }
  bool busy() const override { return sent < 40; }
  void dump(std::ostream& os) const override { os << "sent " << sent; }
  int sent = 0;

 private:
  TimedQueue<Cycle>& out_;
  Cycle next_ = 0, now_ = 0;
};

class Sink final : public Component {
 public:
  Sink(ClockDomain c, TimedQueue<Cycle>& in) : Component("sink", c), in_(in) { in.set_consumer(this); }
  void tick(Cycle now) override {
    while (in_.ready(now)) got.push_back({in_.pop(), now});
  }
  Cycle next_active() const override { return in_.next_ready(); }
  bool busy() const override { return !in_.empty(); }
  void dump(std::ostream& os) const override { os << "queued " << in_.size(); }
  std::vector<std::pair<Cycle, Cycle>> got;  // (sent at, received at)

 private:
  TimedQueue<Cycle>& in_;
};

TEST(Engine, IdleSkippingGivesTheSameResultsAsTickingEveryCycle) {
  auto run = [](bool skip) {
    TimedQueue<Cycle> q(64, 4);
    Pulser p(ClockDomain(1000), q);
    Sink s(ClockDomain(1250), q);  // a slower clock: receive at its first edge >= visibility
    Engine e(EngineOptions{skip, 1'000'000'000});
    e.add(p);
    e.add(s);
    e.run_until_idle();
    return std::make_tuple(s.got, e.now(), e.ticks());
  };
  const auto [got_skip, end_skip, ticks_skip] = run(true);
  const auto [got_all, end_all, ticks_all] = run(false);
  EXPECT_EQ(got_skip, got_all);
  EXPECT_EQ(end_skip, end_all);
  EXPECT_LT(ticks_skip * 5, ticks_all) << "skipping jumps over the idle gaps";
  ASSERT_EQ(got_skip.size(), 40u);
  for (auto [sent, received] : got_skip) EXPECT_GE(received * 1250, (sent + 4) * 1000);
}

class Stuck final : public Component {
 public:
  explicit Stuck(bool schedule) : Component("stuck-unit", ClockDomain(1000)), schedule_(schedule) {}
  void tick(Cycle now) override { now_ = now; }
  Cycle next_active() const override { return schedule_ ? now_ + 1 : kNever; }
  bool busy() const override { return true; }
  void dump(std::ostream& os) const override { os << "holding 1 request forever"; }

 private:
  bool schedule_;
  Cycle now_ = 0;
};

// The message of the SimulationError that running `e` must throw ("" and a failure if none).
std::string simulation_error(Engine& e) {
  try {
    e.run_until_idle();
  } catch (const SimulationError& err) {
    return err.what();
  }
  ADD_FAILURE() << "expected a SimulationError";
  return {};
}

TEST(Engine, WatchdogAbortsWithAStateDump) {
  Stuck spin(true);
  Engine e(EngineOptions{true, 5000 * 1000});
  e.add(spin);
  const std::string what = simulation_error(e);
  EXPECT_NE(what.find("watchdog"), std::string::npos) << what;
  EXPECT_NE(what.find("stuck-unit"), std::string::npos) << what;
  EXPECT_NE(what.find("holding 1 request forever"), std::string::npos) << what;
  EXPECT_LE(e.now(), Ps{5002 * 1000});
  Stuck dead(false);
  Engine e2;
  e2.add(dead);
  EXPECT_THROW(e2.run_until_idle(), SimulationError) << "busy with nothing scheduled is a deadlock";
}

// Stands in for an owner-ticked L1: counts the ticks it gets (from the engine: none).
class Owned final : public Component {
 public:
  explicit Owned(bool busy) : Component("owned-l1", ClockDomain(1000)), busy_(busy) {}
  void tick(Cycle) override { ++ticks; }
  Cycle next_active() const override { return 0; }  // always "due": the engine must still not tick it
  bool busy() const override { return busy_; }
  void dump(std::ostream& os) const override { os << "rab rows 1/16"; }
  int ticks = 0;

 private:
  bool busy_;
};

// A passive component (Engine::add_passive) is never ticked by the engine, but its busy
// flag keeps a run going and the dump lists it: a unit that never ticks its L1 ends in a
// deadlock error that shows the L1, not in a run that stops early.
TEST(Engine, PassiveComponentsAreNeverTickedButCountAsBusyAndAreDumped) {
  for (const bool busy : {false, true}) {
    SCOPED_TRACE(busy ? "busy" : "idle");
    TimedQueue<Cycle> q(64, 4);
    Pulser p(ClockDomain(1000), q);
    Sink s(ClockDomain(1000), q);
    Owned owned(busy);
    Engine e;
    e.add(p);
    e.add(s);
    e.add_passive(owned);
    if (!busy) {
      e.run_until_idle();
    } else {  // a deadlock: the passive component stays busy and nothing is scheduled
      const std::string what = simulation_error(e);
      EXPECT_NE(what.find("deadlock"), std::string::npos) << what;
      EXPECT_NE(what.find("[ticked by its owner] owned-l1"), std::string::npos) << what;
      EXPECT_NE(what.find("rab rows 1/16"), std::string::npos) << what;
    }
    EXPECT_EQ(owned.ticks, 0);
    EXPECT_EQ(s.got.size(), 40u) << "the engine's own components ran to the end";
  }
}

TEST(Stats, CountersAreSharedByNameAndNestInJson) {
  StatsRegistry s;
  std::uint64_t& a = s.counter("l1.trv.hits");
  std::uint64_t& b = s.counter("l1.trv.hits");
  EXPECT_EQ(&a, &b);
  a += 3;
  s.gauge("dram.total.bandwidth_gbps") = 1.5;
  Histogram& h = s.histogram("lat");
  for (std::uint64_t v = 1; v <= 100; ++v) h.add(v);
  const nlohmann::json j = s.to_json();
  EXPECT_EQ(j["l1"]["trv"]["hits"], 3);
  EXPECT_EQ(j["dram"]["total"]["bandwidth_gbps"], 1.5);
  EXPECT_EQ(j["lat"]["p99"], 99);
  EXPECT_EQ(j["lat"]["p50"], 50);
  EXPECT_DOUBLE_EQ(j["lat"]["mean"].get<double>(), 50.5);
  EXPECT_THROW(s.gauge("l1.trv.hits"), std::logic_error);
}

// add(v, n) is n single adds of v: count, mean, quantiles, max, the overflow bin included.
TEST(Stats, HistogramAddOfNSamplesEqualsNSingleAdds) {
  Histogram bulk(16), single(16);
  const std::pair<std::uint64_t, std::uint64_t> runs[] = {{3, 5}, {7, 1}, {3, 2}, {40, 3}, {0, 4}};
  for (const auto& [v, n] : runs) {
    bulk.add(v, n);
    for (std::uint64_t i = 0; i < n; ++i) single.add(v);
  }
  EXPECT_EQ(bulk.count(), 15u);
  EXPECT_EQ(bulk.count(), single.count());
  EXPECT_EQ(bulk.max(), 40u);
  EXPECT_DOUBLE_EQ(bulk.mean(), single.mean());
  for (const double q : {0.1, 0.3, 0.5, 0.7, 0.9, 1.0}) EXPECT_EQ(bulk.quantile(q), single.quantile(q)) << q;
}

}  // namespace
}  // namespace lvbrt::sim
