// The channel calls the registered schedulers' choice inline (SchedulerKind) and any other
// scheduler through DramScheduler::pick(). Both ways must schedule alike: a scheduler of kind
// kOther that makes FR-FCFS's choice through pick() gives the same commands and completions
// as the registered "frfcfs", and FCFS's kind is its own.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lvbrt/sim/core/stats.h"
#include "lvbrt/sim/dram/dram_channel.h"
#include "lvbrt/sim/dram/dram_config.h"
#include "lvbrt/sim/dram/scheduler.h"

namespace lvbrt::sim {
namespace {

// FR-FCFS's choice, but of kind kOther, so the channel has to call pick().
class CountingFrFcfs final : public DramScheduler {
 public:
  int pick(std::span<const QueuedRequest> bank_queue, std::uint32_t open_row, bool) const override {
    ++calls;
    return first_ready_fcfs_pick(bank_queue, open_row);
  }
  mutable int calls = 0;
};

struct ChannelRun {
  std::vector<CommandRecord> commands;
  std::vector<DramCompletion> completions;
};

// One channel ticked in every cycle, fed a fixed script of (bank, row) reads two cycles apart
// whenever it has room.
ChannelRun run_channel(const DramScheduler& scheduler) {
  DramConfig config;
  config.sched_queue = 4;
  const DerivedTiming derived = derive_timing(config.timing, config.burst_length, config.data_command_ratio,
                                              config.bus_bytes_per_chip, config.chips_per_channel);
  StatsRegistry stats;
  const ChannelStats s{&stats.counter("reads"),       &stats.counter("writes"),          &stats.counter("row_hits"),
                       &stats.counter("row_misses"),  &stats.counter("row_conflicts"),   &stats.counter("activates"),
                       &stats.counter("precharges"),  &stats.counter("refreshes"),       &stats.counter("bytes"),
                       &stats.counter("bus_busy_cycles"), &stats.histogram("latency")};
  DramChannel channel(config, derived, scheduler, s);
  ChannelRun run;
  channel.set_command_log(&run.commands);
  struct Read {
    std::uint32_t bank, row;
  };
  // Open-row hits behind conflicts, so FR-FCFS reorders within a bank.
  const std::vector<Read> script{{0, 1}, {0, 2}, {0, 1}, {1, 5}, {0, 2}, {1, 5}, {1, 6},
                                 {0, 1}, {2, 3}, {1, 5}, {2, 4}, {2, 3}, {0, 2}, {1, 6}};
  std::size_t sent = 0;
  std::vector<DramCompletion> done;
  Cycle next = kNever;
  for (Cycle c = 0; c < 2000; ++c) {
    if (sent < script.size() && c % 2 == 0 && channel.can_accept()) {
      channel.enqueue(sent, 0, script[sent].bank, script[sent].row, 64, false, c + 1, false);
      ++sent;
    }
    DramChannel::tick_due(&channel, 1, c, done, &next);
  }
  run.completions = done;
  EXPECT_EQ(run.completions.size(), script.size());
  return run;
}

TEST(DramScheduler, RegisteredSchedulersHaveTheirKind) {
  EXPECT_EQ(make_scheduler("frfcfs")->kind(), SchedulerKind::kFrFcfs);
  EXPECT_EQ(make_scheduler("fcfs")->kind(), SchedulerKind::kFcfs);
  EXPECT_EQ(CountingFrFcfs().kind(), SchedulerKind::kOther);
}

TEST(DramScheduler, ASchedulerOfKindOtherIsCalledThroughPickAndSchedulesAlike) {
  const auto registered = make_scheduler("frfcfs");
  const CountingFrFcfs other;
  const ChannelRun inline_run = run_channel(*registered);
  const ChannelRun virtual_run = run_channel(other);
  EXPECT_GT(other.calls, 0);
  ASSERT_EQ(inline_run.commands.size(), virtual_run.commands.size());
  for (std::size_t i = 0; i < inline_run.commands.size(); ++i) {
    const CommandRecord &a = inline_run.commands[i], &b = virtual_run.commands[i];
    EXPECT_EQ(a.cycle, b.cycle) << i;
    EXPECT_EQ(a.command, b.command) << i;
    EXPECT_EQ(a.bank, b.bank) << i;
    EXPECT_EQ(a.id, b.id) << i;
  }
  ASSERT_EQ(inline_run.completions.size(), virtual_run.completions.size());
  for (std::size_t i = 0; i < inline_run.completions.size(); ++i) {
    EXPECT_EQ(inline_run.completions[i].id, virtual_run.completions[i].id) << i;
    EXPECT_EQ(inline_run.completions[i].cycle, virtual_run.completions[i].cycle) << i;
  }
  // FR-FCFS did reorder (a later open-row hit before an earlier conflict), so the run tests
  // the choice and not only arrival order.
  bool reordered = false;
  for (std::size_t i = 1; i < inline_run.completions.size(); ++i)
    reordered = reordered || inline_run.completions[i].id < inline_run.completions[i - 1].id;
  EXPECT_TRUE(reordered);
}

}  // namespace
}  // namespace lvbrt::sim
