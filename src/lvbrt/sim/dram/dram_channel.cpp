#include "lvbrt/sim/dram/dram_channel.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <span>

namespace lvbrt::sim {
namespace {

// Drops the entries before `head` (already taken): at once when nothing is left, else once
// enough have gathered that moving the rest is cheap per entry taken.
template <class T>
void pop_front_done(std::vector<T>& v, std::size_t& head) {
  if (head == v.size()) {
    v.clear();
    head = 0;
  } else if (head >= 32) {
    v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(head));
    head = 0;
  }
}

// Bank count rounded up to whole groups of kBankGroup.
std::size_t padded_to_group(std::uint32_t banks) {
  return (banks + DramChannel::kBankGroup - 1) / DramChannel::kBankGroup * DramChannel::kBankGroup;
}

}  // namespace

const char* command_name(DramCommand c) {
  switch (c) {
    case DramCommand::kActivate: return "ACT";
    case DramCommand::kPrecharge: return "PRE";
    case DramCommand::kRead: return "RD";
    case DramCommand::kWrite: return "WR";
    case DramCommand::kRefresh: return "REF";
  }
  return "?";
}

DramChannel::DramChannel(const DramConfig& config, const DerivedTiming& derived, const DramScheduler& scheduler,
                         ChannelStats stats)
    : t_(config.timing),
      d_(derived),
      scheduler_(scheduler),
      scheduler_kind_(scheduler.kind()),
      stats_(stats),
      capacity_(config.sched_queue),
      atom_bytes_(derived.atom_bytes),
      extra_latency_(config.extra_latency),
      slots_(config.sched_queue),
      banks_(config.timing.nbk),
      bank_ready_(config.timing.nbk, kNever),
      bank_step_(config.timing.nbk, kStepActivate),
      padded_banks_(padded_to_group(config.timing.nbk)),
      command_ok_(padded_banks_, kNever),
      all_banks_(config.timing.nbk == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << config.timing.nbk) - 1) {
  for (int i = static_cast<int>(capacity_) - 1; i >= 0; --i) free_.push_back(i);
  idle_banks_ = all_banks_;
  arrivals_.reserve(capacity_);
  bank_queue_.resize(config.timing.nbk);
  bank_queue_head_.assign(config.timing.nbk, 0);
  if (config.refresh) refresh_due_ = t_.tREFI, next_ = refresh_due_;
  plan_commands();
}

// The test inline: in about half the calls (random trace) no idle bank has a request waiting,
// and then the loop would change nothing.
[[gnu::always_inline]] inline void DramChannel::assign_idle_banks() {
  if ((idle_banks_ & queued_banks_) != 0) assign_waiting_requests();
}

// Arrivals become visible in order (their visible cycles never decrease).
void DramChannel::accept_arrivals(Cycle c) {
  std::size_t n = arrivals_head_;
  while (n < arrivals_.size() && slots_[static_cast<std::size_t>(arrivals_[n])].arrival <= c) ++n;
  if (n == arrivals_head_) return;
  for (std::size_t i = arrivals_head_; i < n; ++i) queue_visible(arrivals_[i]);
  arrivals_head_ = n;
  pop_front_done(arrivals_, arrivals_head_);
  next_arrival_ = arrivals_head_ != arrivals_.size() ? slots_[static_cast<std::size_t>(arrivals_[arrivals_head_])].arrival : kNever;
  assign_idle_banks();
  plan_assignments();
}

// Inlined into its two callers (issue() after a freed slot, accept_arrivals()): it runs for
// nearly every request, and its call with the register saves cost more than a second copy.
//
// Lets the scheduler hand queued requests to idle banks until nothing changes (FCFS may
// unblock another bank by starting the head). The row outcome is fixed here: the bank's
// row buffer cannot change before this request's own commands. A bank is shown only its own
// waiting requests (in arrival order, as the channel-wide queue filtered to the bank), so
// banks with none waiting are not asked.
[[gnu::always_inline]] inline void DramChannel::assign_waiting_requests() {
  bool left_idle = true;
  while (left_idle && queued_banks_ != 0) {
    // The banks to ask, in bank order. A pass changes only the banks it assigns, so the set
    // stays valid. Another pass can assign something only when this one left a candidate
    // idle and assigned another: an assigned bank is busy and the queue only shrinks, so
    // after a pass that assigned every candidate no bank is idle with requests queued.
    std::uint64_t candidates = idle_banks_ & queued_banks_;
    bool changed = false;
    left_idle = false;
    for (; candidates != 0; candidates &= candidates - 1) {
      const auto b = static_cast<std::uint32_t>(std::countr_zero(candidates));
      Bank& bank = banks_[b];
      std::vector<QueuedRequest>& queue = bank_queue_[b];
      std::size_t& head = bank_queue_head_[b];
      assert(bank.current < 0 && head < queue.size());
      const std::span<QueuedRequest> waiting(queue.data() + head, queue.size() - head);
      const auto holds_channel_oldest = [&] { return slots_[static_cast<std::size_t>(oldest_)].bank == b; };
      int k;
      switch (scheduler_kind_) {  // the registered schedulers' choice inline (scheduler.h)
        case SchedulerKind::kFrFcfs: k = first_ready_fcfs_pick(waiting, bank.open_row); break;
        case SchedulerKind::kFcfs: k = fcfs_pick(holds_channel_oldest()); break;
        default: k = scheduler_.pick(waiting, bank.open_row, holds_channel_oldest()); break;
      }
      if (k < 0) {
        left_idle = true;
        continue;
      }
      const int s = waiting[static_cast<std::size_t>(k)].slot;
      // The ones before it move up one (FR-FCFS takes the first to the open row, usually
      // near the front), so the queue keeps its order.
      for (std::size_t i = static_cast<std::size_t>(k); i != 0; --i) waiting[i] = waiting[i - 1];
      ++head;
      pop_front_done(queue, head);
      if (queue.empty()) queued_banks_ &= ~(std::uint64_t{1} << b);
      bank.current = s;
      const Request& r = slots_[static_cast<std::size_t>(s)];
      (r.older >= 0 ? slots_[static_cast<std::size_t>(r.older)].newer : oldest_) = r.newer;
      (r.newer >= 0 ? slots_[static_cast<std::size_t>(r.newer)].older : newest_) = r.older;
      update_bank(b);
      ++*(r.write ? stats_.writes : stats_.reads);
      if (bank.open_row == r.row)
        ++*stats_.row_hits;
      else if (bank.open_row == kNoRow)
        ++*stats_.row_misses;
      else
        ++*stats_.row_conflicts;
      changed = true;
      if (queued_banks_ == 0) break;
    }
    left_idle = left_idle && changed;
  }
}

// The steps below run once per command or assignment; they are inlined into their callers.
[[gnu::always_inline]] inline void DramChannel::update_bank(std::uint32_t b) {
  stale_banks_ |= std::uint64_t{1} << b;
  const Bank& bank = banks_[b];
  column_banks_ &= ~(std::uint64_t{1} << b);
  if (bank.current < 0) {
    bank_ready_[b] = kNever;
    idle_banks_ |= std::uint64_t{1} << b;
    return;
  }
  idle_banks_ &= ~(std::uint64_t{1} << b);
  const Request& r = slots_[static_cast<std::size_t>(bank.current)];
  if (bank.open_row == r.row) {
    bank_step_[b] = r.write ? kStepWrite : kStepRead;
    bank_ready_[b] = r.write ? bank.wr_ok : bank.rd_ok;
    column_banks_ |= std::uint64_t{1} << b;
  } else if (bank.open_row != kNoRow) {
    bank_step_[b] = kStepPrecharge;
    bank_ready_[b] = bank.pre_ok;
  } else {
    bank_step_[b] = kStepActivate;
    bank_ready_[b] = bank.act_ok;
  }
}

[[gnu::always_inline]] inline void DramChannel::set_next_command(Cycle n) {
  next_command_ = n;
  next_issue_ = std::max(std::min(next_command_, refresh_due_), cmd_ok_);
}

// A bank's command is legal at cycle c exactly when c >= command_ok_[b]: both its bank-level
// cycle and its step's channel limit have passed. A bank's own cycle and step change only in
// update_bank(), which marks the bank stale; a channel limit moves only in column() (RD/WR
// limits) and with an ACT (the ACT limit), which mark every bank whose step reads that limit.
// So recomputing the stale banks after the last change gives every bank's current value, and
// it holds for every later cycle until the next change.
[[gnu::always_inline]] inline Cycle DramChannel::plan_stale_banks() {
  Cycle n = kNever;
  for (std::uint64_t stale = stale_banks_; stale != 0; stale &= stale - 1) {
    const auto b = static_cast<std::size_t>(std::countr_zero(stale));
    const Cycle ready = bank_ready_[b], channel = step_limit_[bank_step_[b]];
    command_ok_[b] = ready > channel ? ready : channel;  // idle banks: bank_ready_ is kNever
    n = std::min(n, command_ok_[b]);
  }
  stale_banks_ = 0;
  return n;
}

// Exact: the banks that are not stale keep their current command_ok_, so the minimum over all
// banks is the minimum of theirs and of the stale banks' new values. Theirs is read before
// plan_stale_banks() stores the stale ones (a stale bank's entry reads as kNever, all ones,
// without a branch), and the new values' minimum comes back in a register, so no wide load
// follows narrow stores to the same entries (where the native profile put the most samples
// of tick_due); natively faster in three sets of runs, though more instructions in the
// scalar build. The first group (every channel has one) is taken apart with constant
// indices: a loop over an unknown number of groups is vectorized across groups, and one
// group then runs that loop's remainder code (an earlier form written as one loop was
// slower on random).
[[gnu::always_inline]] inline void DramChannel::plan_commands() {
  const std::uint64_t stale = stale_banks_;
  const auto kept_min = [this, stale](std::size_t g) {
    const std::uint64_t group_stale = stale >> g;
    Cycle n = kNever;
    for (std::size_t k = 0; k < kBankGroup; ++k) n = std::min(n, command_ok_[g + k] | (0 - (group_stale >> k & 1)));
    return n;
  };
  Cycle n = kept_min(0);
  for (std::size_t g = kBankGroup; g < padded_banks_; g += kBankGroup) n = std::min(n, kept_min(g));
  set_next_command(std::min(n, plan_stale_banks()));
}

[[gnu::always_inline]] inline void DramChannel::refresh_next_command() {
  if (stale_banks_ != 0) plan_commands();
}

// After arrivals, from a planned channel: the only change is requests handed to idle banks
// (assign_idle_banks() touches no other bank and no channel limit), whose command_ok_ was
// kNever, so the minimum over all banks can only fall to one of theirs.
[[gnu::always_inline]] inline void DramChannel::plan_assignments() {
  if (stale_banks_ == 0) return;
  set_next_command(std::min(next_command_, plan_stale_banks()));
}

[[gnu::always_inline]] inline void DramChannel::row_command(Cycle c, std::uint32_t b, DramCommand cmd, std::uint32_t row) {
  Bank& bank = banks_[b];
  if (cmd == DramCommand::kActivate) {
    bank.open_row = row;
    bank.rd_ok = c + t_.tRCD;
    bank.wr_ok = c + d_.tRCDWR;
    bank.pre_ok = c + t_.tRAS;
    bank.act_ok = c + t_.tRC;
    Cycle& act_limit = step_limit_[kStepActivate];
    act_limit = c + t_.tRRD;
    stale_banks_ |= all_banks_ & ~column_banks_ & ~idle_banks_;  // the ACT limit moves (tRRD, tFAW): row steps
    if (t_.tFAW) {  // the ring of the last four ACTs is read only for tFAW
      faw_[faw_pos_] = c;
      faw_pos_ = (faw_pos_ + 1) % 4;
      ++acts_;
      if (acts_ >= 4)  // faw_pos_: now the oldest of the last four ACTs
        act_limit = std::max(act_limit, faw_[faw_pos_] + t_.tFAW);
    }
    ++*stats_.activates;
  } else {
    bank.open_row = kNoRow;
    bank.act_ok = std::max(bank.act_ok, c + t_.tRP);
    ++*stats_.precharges;
  }
  update_bank(b);
  log(c, cmd, b, row, bank.current);
}

// A column command moves one atom; the request leaves the queue with its last one and its
// data completes CL (WL) plus the burst's data cycles later. Nothing after that command can
// move the completion (refresh, later commands and the queue touch only requests still
// held), so the request is handed over now with its completion cycle, and its latency, a
// sum in the histogram, is counted now.
[[gnu::always_inline]] inline bool DramChannel::column(Cycle c, std::uint32_t b, std::vector<DramCompletion>& done) {
  Bank& bank = banks_[b];
  Request& r = slots_[static_cast<std::size_t>(bank.current)];
  stale_banks_ |= column_banks_;  // the channel's column limits move even when no bank's step does
  if (r.write) {
    bank.pre_ok = std::max(bank.pre_ok, c + d_.tWTP);
    step_limit_[kStepRead] = std::max(step_limit_[kStepRead], c + d_.tWTR);
    step_limit_[kStepWrite] = c + d_.col_to_col;
  } else {
    bank.pre_ok = std::max(bank.pre_ok, c + d_.tRTP);
    step_limit_[kStepRead] = c + d_.col_to_col;
    step_limit_[kStepWrite] = std::max(step_limit_[kStepWrite], c + d_.tRTW);
  }
  *stats_.bytes += atom_bytes_;
  *stats_.bus_busy_cycles += d_.burst_cycles;
  log(c, r.write ? DramCommand::kWrite : DramCommand::kRead, b, r.row, bank.current);
  if (--r.atoms_left != 0) return false;  // the bank's next step (the next column) is unchanged
  const Cycle completes = c + (r.write ? t_.WL : t_.CL) + d_.burst_cycles + extra_latency_;
  stats_.latency->add(completes - r.arrival);
  done.push_back({r.id, r.client, completes});
  free_.push_back(bank.current);
  bank.current = -1;
  update_bank(b);
  --held_;
  return true;
}

// All-bank refresh (off by default): once due, stop new row and column work, close every
// bank as its tRAS/tWTP/tRTP allow, then REF; banks reopen tRFC later.
void DramChannel::refresh_step(Cycle c) {
  for (std::uint32_t b = 0; b < banks_.size(); ++b) {
    Bank& bank = banks_[b];
    if (bank.open_row != kNoRow) {
      if (c >= bank.pre_ok) {
        row_command(c, b, DramCommand::kPrecharge, bank.open_row);
        cmd_ok_ = c + 1;
      }
      return;
    }
  }
  Cycle ready = 0;
  for (const Bank& bank : banks_) ready = std::max(ready, bank.act_ok);
  if (c < ready) return;
  for (Bank& bank : banks_) bank.act_ok = c + t_.tRFC;
  for (std::uint32_t b = 0; b < banks_.size(); ++b) update_bank(b);
  ++*stats_.refreshes;
  log(c, DramCommand::kRefresh, 0, 0, -1);
  cmd_ok_ = c + 1;
  refresh_due_ += t_.tREFI;
}

[[gnu::always_inline]] inline bool DramChannel::issue(Cycle c, std::vector<DramCompletion>& done) {
  assert(c >= next_issue_);  // so c >= cmd_ok_ and a bank or the refresh has work
  if (c >= refresh_due_) {
    refresh_step(c);
    refresh_next_command();
    return false;
  }
  // Column commands first, then row commands; banks taken round-robin (from_prio_). Which
  // bank is legal is unpredictable, so the legal ones are gathered as bit masks without
  // branches and the first at or after the round-robin start wins. The channel was planned
  // after the last change, so command_ok_ is current (plan_commands()).
  std::uint64_t legal_now = 0;
  for (std::size_t g = 0; g < padded_banks_; g += kBankGroup) {
    std::uint64_t group = 0;
    for (std::size_t k = 0; k < kBankGroup; ++k) group |= std::uint64_t{command_ok_[g + k] <= c} << k;
    legal_now |= group << g;
  }
  const std::uint64_t column_legal = legal_now & column_banks_, row_legal = legal_now & ~column_banks_;
  const auto first_from_prio = [this](std::uint64_t legal) {
    const std::uint64_t at_or_after = legal & from_prio_;
    return static_cast<std::uint32_t>(std::countr_zero(at_or_after ? at_or_after : legal));
  };
  bool freed = false;
  if (column_legal) {
    const std::uint32_t b = first_from_prio(column_legal);
    freed = column(c, b, done);
    cmd_ok_ = c + 1;
    from_prio_ = (~std::uint64_t{0} << b) << 1;
    if (freed) assign_idle_banks();
  } else if (row_legal) {
    const std::uint32_t b = first_from_prio(row_legal);
    const Bank& bank = banks_[b];
    if (bank.open_row == kNoRow)
      row_command(c, b, DramCommand::kActivate, slots_[static_cast<std::size_t>(bank.current)].row);
    else
      row_command(c, b, DramCommand::kPrecharge, bank.open_row);
    cmd_ok_ = c + 1;
    from_prio_ = (~std::uint64_t{0} << b) << 1;
  }
  refresh_next_command();
  return freed;
}

// A tick does a part's work exactly when that part's cycle has come: the head arrival's
// visible cycle, the first cycle issue() has a command or a refresh step (next_issue_). Each
// is kept current by the code that changes its inputs: only the two parts change the banks or
// the channel limits, and each plans the channel before it returns, so issue() finds it
// planned and next_issue_ is current when the tick ends. A completion needs no tick of its
// own: it is handed over at the last column command (column()).
[[gnu::always_inline]] inline bool DramChannel::tick(Cycle c, std::vector<DramCompletion>& done) {
  if (next_arrival_ <= c) accept_arrivals(c);
  const bool freed = next_issue_ <= c && issue(c, done);
  next_ = std::max(c + 1, std::min(next_arrival_, next_issue_));
  return freed;
}

// The channel ticks and their commands (tick(), issue() and its steps) are inlined here.
std::uint64_t DramChannel::tick_due(DramChannel* channels, std::uint64_t due, Cycle c, std::vector<DramCompletion>& done,
                                    Cycle* next) {
  std::uint64_t freed = 0;
  for (; due != 0; due &= due - 1) {
    const auto i = static_cast<std::size_t>(std::countr_zero(due));
    freed |= std::uint64_t{channels[i].tick(c, done)} << i;
    next[i] = channels[i].next_;
  }
  return freed;
}

}  // namespace lvbrt::sim
