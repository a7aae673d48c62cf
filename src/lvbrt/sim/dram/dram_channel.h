#pragma once
// One GDDR3 channel: a request queue, banks with row buffers, one command bus and one data
// bus (tni-simulator.md §1.4 restated). Timing is kept as "earliest legal cycle" per command
// (bank and channel level), so the channel can tell the engine exactly when its next command
// may issue and skip the cycles in between; a tick in any other cycle changes nothing.

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "lvbrt/sim/core/stats.h"
#include "lvbrt/sim/core/time.h"
#include "lvbrt/sim/dram/address_map.h"
#include "lvbrt/sim/dram/dram_config.h"
#include "lvbrt/sim/dram/scheduler.h"

namespace lvbrt::sim {

enum class DramCommand : std::uint8_t { kActivate, kPrecharge, kRead, kWrite, kRefresh };
const char* command_name(DramCommand c);

/// One issued command, for tests and debugging (enabled with DramChannel::set_command_log).
struct CommandRecord {
  Cycle cycle;
  DramCommand command;
  std::uint32_t bank, row;
  std::uint64_t id;  ///< request id (0 for refresh)
};

/// A request whose last column command has issued, handed to the facade in that cycle:
/// its data completes at `cycle`, later (CL or WL plus the burst and extra_latency).
struct DramCompletion {
  std::uint64_t id;
  std::uint16_t client;
  Cycle cycle;
};

/// Per-channel statistics, registered as dram.ch<N>.<name>.
struct ChannelStats {
  std::uint64_t *reads, *writes, *row_hits, *row_misses, *row_conflicts, *activates, *precharges, *refreshes, *bytes,
      *bus_busy_cycles;
  Histogram* latency;  ///< DRAM cycles from arrival to completion
};

// Aligned to a host cache line, like L1Cache, so its hot fields' lines do not depend on the
// placement of the channel vector.
class alignas(64) DramChannel {
 public:
  /// The per-bank scans (and the facade's per-channel ones) run over whole groups of this many
  /// entries: a fixed-width inner loop the compiler unrolls, one vector compare where the host
  /// has it; see command_ok_.
  static constexpr std::size_t kBankGroup = 8;

  DramChannel(const DramConfig& config, const DerivedTiming& derived, const DramScheduler& scheduler, ChannelStats stats);

  /// Room for another request (the queue holds requests until their last column command).
  bool can_accept() const { return held_ < capacity_; }
  /// A request decoded to this channel (bank and row of its DramLocation), visible from cycle
  /// `visible`. `ticked_when_due`: the channel is ticked only in the cycles its next_active()
  /// names (the facade's skip mode), which lets a request the channel could not see before its
  /// next tick anyway be queued at once (see the definition).
  void enqueue(std::uint64_t id, std::uint16_t client, std::uint32_t bank, std::uint32_t row, std::uint32_t bytes,
               bool write, Cycle visible, bool ticked_when_due);

  /// Does cycle c's work in channels[i] for each bit i of `due`, in index order, and writes
  /// each one's next_active() to next[i]. A request whose last column command issues in c is
  /// appended to `done` (at most one per channel, with its completion cycle). Returns the set
  /// of channels that freed a queue slot in this cycle (every channel that appended to `done`
  /// did). One call for all due channels, so a command costs no call of its own.
  static std::uint64_t tick_due(DramChannel* channels, std::uint64_t due, Cycle c, std::vector<DramCompletion>& done,
                                Cycle* next);
  /// Earliest cycle after the last tick with work; kNever when empty (and refresh off).
  Cycle next_active() const { return next_; }
  /// Holds requests (queued or being served). A request's data in flight after its last
  /// column command is the client's to hold (it has been told when it lands).
  bool busy() const { return held_ != 0; }
  std::uint32_t held() const { return held_; }
  std::uint32_t room() const { return capacity_ - held_; }  ///< free queue slots

  void set_command_log(std::vector<CommandRecord>* log) { log_ = log; }

 private:
  struct Request {
    std::uint64_t id;
    Cycle arrival;
    std::uint32_t bank, row;
    std::uint16_t client;
    std::uint16_t atoms_left;
    bool write;
    int older, newer;  // neighbours in the channel's arrival order while waiting (-1: none)
  };
  struct Bank {
    std::uint32_t open_row = kNoRow;
    int current = -1;  // index into slots_, -1 when idle
    Cycle act_ok = 0, rd_ok = 0, wr_ok = 0, pre_ok = 0;
  };
  // The command a bank's current request needs next; indexes the channel-level constraints.
  enum Step : std::uint8_t { kStepRead, kStepWrite, kStepPrecharge, kStepActivate, kSteps };

  bool tick(Cycle c, std::vector<DramCompletion>& done);  // one channel's part of tick_due(); true: freed
  // The two parts of a tick; each ends with the channel planned.
  void accept_arrivals(Cycle c);
  // Slot s joins its bank's queue and the arrival order (inline: enqueue() calls it).
  void queue_visible(int s) {
    Request& r = slots_[static_cast<std::size_t>(s)];
    bank_queue_[r.bank].push_back({r.row, s});
    queued_banks_ |= std::uint64_t{1} << r.bank;
    r.older = newest_;
    (newest_ >= 0 ? slots_[static_cast<std::size_t>(newest_)].newer : oldest_) = s;
    newest_ = s;
  }
  bool issue(Cycle c, std::vector<DramCompletion>& done);  // at most one command; true when a slot was freed
  void assign_idle_banks();        // assign_waiting_requests() when an idle bank has some
  void assign_waiting_requests();
  bool column(Cycle c, std::uint32_t b, std::vector<DramCompletion>& done);  // true: the request left
  void row_command(Cycle c, std::uint32_t b, DramCommand cmd, std::uint32_t row);
  void update_bank(std::uint32_t b);  // recomputes bank b's cached step and bank-level cycle
  void set_next_command(Cycle n);  // next_command_ = n and the next_issue_ that follows
  Cycle plan_stale_banks();     // recomputes the stale banks' command_ok_; returns their minimum
  void plan_commands();         // plan_stale_banks(), then next_command_ from all banks
  void refresh_next_command();  // plan_commands() after a state change
  void plan_assignments();      // the same after only assign_idle_banks() changed the channel
  void refresh_step(Cycle c);
  // Inline, and given the request's slot (-1: none), so a command reads the request's id only
  // when a log is set.
  void log(Cycle c, DramCommand cmd, std::uint32_t bank, std::uint32_t row, int slot) {
    if (log_) log_->push_back({c, cmd, bank, row, slot >= 0 ? slots_[static_cast<std::size_t>(slot)].id : 0});
  }

  const DramTiming t_;
  const DerivedTiming d_;
  const DramScheduler& scheduler_;
  const SchedulerKind scheduler_kind_;  // scheduler_.kind(), read per assignment
  ChannelStats stats_;
  std::uint32_t capacity_, atom_bytes_, extra_latency_;

  std::vector<Request> slots_;
  std::vector<int> free_;
  std::vector<int> arrivals_;         // slots not yet visible, in arrival order, from arrivals_head_
  // Visible, unassigned requests: per bank oldest first (what the scheduler sees), and all of
  // them in arrival order as a list through Request::older/newer (the channel's oldest is
  // the head, for FCFS), so taking one moves no other.
  // A bank's queue starts at its head index (taking the oldest only moves the head; taking
  // another moves the ones before it), compacted with pop_front_done().
  std::vector<std::vector<QueuedRequest>> bank_queue_;
  std::vector<std::size_t> bank_queue_head_;
  int oldest_ = -1, newest_ = -1;
  std::vector<Bank> banks_;
  // Per bank, kept in step with banks_ so the per-tick scans read two small arrays: the
  // bank-level earliest cycle of the current request's next command (kNever when idle) and
  // that command's step.
  std::vector<Cycle> bank_ready_;
  std::vector<std::uint8_t> bank_step_;
  std::size_t padded_banks_;  // command_ok_.size(), kept: the scans' bound is then one load
  // Per bank, from the last plan_commands(): the earliest cycle its next command is legal at
  // bank and channel level, max(bank_ready_, the step's channel limit); kNever when idle.
  // Padded with kNever to whole kBankGroups: a padding entry is never legal and never the
  // minimum, so the scans over the padded array give the results of scans over the banks.
  std::vector<Cycle> command_ok_;
  std::uint64_t all_banks_;           // bits 0 .. nbk - 1
  std::uint64_t column_banks_ = 0;    // bit b: bank b's next command is a RD or WR
  std::uint64_t idle_banks_ = 0;      // bit b: bank b has no current request
  std::uint64_t queued_banks_ = 0;    // bit b: bank b's queue is not empty
  // Entries before the head are taken; the vector is compacted now and then (pop_front).
  std::size_t arrivals_head_ = 0;
  std::uint32_t held_ = 0;
  // Round-robin start for command selection, as the banks at or after it: the banks after the
  // last one served. After the last bank that set is empty, and an empty set selects from
  // bank 0, where the round robin wraps to.
  std::uint64_t from_prio_ = ~std::uint64_t{0};
  Cycle cmd_ok_ = 0;
  // Channel-level earliest cycle per step: RD and WR (tCCD, turnarounds), none for PRE, ACT
  // (tRRD and, when on, tFAW). Updated with the commands that move them.
  Cycle step_limit_[kSteps] = {0, 0, 0, 0};
  Cycle faw_[4] = {0, 0, 0, 0};       // last four ACT cycles (ring), kept only when tFAW is on
  std::uint32_t faw_pos_ = 0, acts_ = 0;
  Cycle refresh_due_ = kNever;         // next all-bank refresh; kNever when refresh is off
  // The minimum of command_ok_ as of the last bank or channel-limit change (commands,
  // assignments): a tick in which no command can issue (only arrivals or completions) skips
  // issue() and the per-bank pass. stale_banks_ marks the banks whose command_ok_ a change
  // has made out of date.
  Cycle next_command_ = kNever;
  std::uint64_t stale_banks_ = 0;
  // What tick() tests: the head arrival's visible cycle (kNever when none) and
  // max(min(next_command_, refresh_due_), cmd_ok_), the first cycle in which issue() has work
  // (plan_commands(); cmd_ok_ and refresh_due_ change only with a command or a refresh,
  // which mark banks stale).
  Cycle next_arrival_ = kNever, next_issue_ = kNever;
  Cycle next_ = kNever;
  std::vector<CommandRecord>* log_ = nullptr;
};

// enqueue() is inline: a few stores the facade would otherwise call for.
inline void DramChannel::enqueue(std::uint64_t id, std::uint16_t client, std::uint32_t bank, std::uint32_t row,
                                 std::uint32_t bytes, bool write, Cycle visible, bool ticked_when_due) {
  assert(can_accept());
  const int s = free_.back();
  free_.pop_back();
  const auto atoms = static_cast<std::uint16_t>(std::max<std::uint32_t>(1, (bytes + atom_bytes_ - 1) / atom_bytes_));
  slots_[static_cast<std::size_t>(s)] = {id, visible, bank, row, client, atoms, write, -1, -1};
  ++held_;
  // Queued at once when its bank is busy, no tick comes before `visible` (next_ >= visible)
  // and no earlier arrival waits: the tick at `visible` would only have queued it (a busy
  // bank is assigned nothing), and any arrival after it that cycle still queues behind it, so
  // the first tick at or after `visible` finds the queues as before. That tick would change
  // nothing else, so the channel is not ticked for it. (A request to an idle bank waits for
  // its tick: a request arriving with it may be the one the scheduler picks.)
  if (ticked_when_due && next_ >= visible && arrivals_head_ == arrivals_.size() && !(idle_banks_ >> bank & 1)) {
    queue_visible(s);
    return;
  }
  arrivals_.push_back(s);
  next_arrival_ = std::min(next_arrival_, visible);  // the head's: visible cycles never decrease
  next_ = std::min(next_, visible);
}

}  // namespace lvbrt::sim
