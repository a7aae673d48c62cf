#pragma once
// The deterministic clock (tni-simulator.md §2.3): a fixed-order component list; each step
// jumps to the earliest time any component has work, then ticks the due components in list
// order. `skip_idle = false` ticks every component at every edge of its clock instead.

#include <cstdint>
#include <string>
#include <vector>

#include "lvbrt/sim/core/component.h"
#include "lvbrt/sim/core/sim_error.h"
#include "lvbrt/sim/core/time.h"

namespace lvbrt::sim {

/// Engine knobs ([sim] in the configuration).
struct EngineOptions {
  bool skip_idle = true;      ///< false: tick every cycle (the `--no-skip` reference mode)
  Ps watchdog_ps = 1'000'000'000;  ///< abort after this long without progress while busy
};

/// Runs components. Cost per step is one or two passes over the due-time array (no virtual
/// calls for components that are not due), so it stays cheap for a few dozen components.
class Engine {
 public:
  explicit Engine(EngineOptions options = {}) : options_(options) {}

  /// Appends a component; the order of add() calls is the tick order within a time step.
  void add(Component& c);
  /// Registers a component that another one ticks (an L1 ticked by its unit, L1Cache::
  /// set_owner): it is never ticked or woken by the engine, but dump() lists it and
  /// any_busy() asks it, so the watchdog and the end-of-run checks see its state.
  void add_passive(const Component& c) { passive_.push_back(&c); }

  /// Runs until done() returns true (checked before every step). Throws SimulationError on
  /// deadlock (busy with nothing scheduled) or when the watchdog expires.
  template <class Done>
  void run(Done&& done);

  /// Runs until no component is busy.
  void run_until_idle();

  /// Time of the step being (or last) executed.
  Ps now() const { return now_; }
  std::uint64_t steps() const { return steps_; }
  std::uint64_t ticks() const { return ticks_; }
  const EngineOptions& options() const { return options_; }
  bool any_busy() const;

  /// Every component's name, next active cycle, busy flag and own dump (passive ones last).
  std::string dump() const;

  /// Used by Component::wake: work for component `slot` at absolute time t, which is cycle c
  /// of its clock.
  void wake(std::size_t slot, Ps t, Cycle c) {
    // min_ follows only wakes that lower a due time: in a step it collects the due times the
    // step set, which must all be real (skip_step's shortcut); between steps min_ is already
    // no later than every due time, so an ineffective wake could not lower it anyway.
    if (t < next_[slot]) {
      next_[slot] = t, next_cycle_[slot] = c;
      if (t < min_) min_ = t;
    }
  }
  void note_progress() { last_progress_ = now_; }

 private:
  void begin_run();
  bool skip_step();
  bool no_skip_step();
  [[noreturn]] void fail(const std::string& why) const;
  void check_watchdog(Ps t);

  EngineOptions options_;
  std::vector<Component*> components_;
  std::vector<const Component*> passive_;
  std::vector<Ps> next_;        // due time per component (skip mode)
  std::vector<Cycle> next_cycle_;  // the same as a cycle of the component's clock (saves a division per tick)
  std::vector<Ps> period_;      // clock period per component
  std::vector<Cycle> last_;     // last ticked cycle per component, kNever before the first
  Ps now_ = 0;
  Ps min_ = kNeverPs;
  bool one_clock_ = true;       // every component has the same period
  Ps last_progress_ = 0;
  bool started_ = false;
  std::uint64_t steps_ = 0, ticks_ = 0;
};

inline void Component::wake(Cycle c) {
  if (engine_) engine_->wake(slot_, clock_.ps(c), c);
}
inline void Component::note_progress() {
  if (engine_) engine_->note_progress();
}
inline bool Component::skip_idle() const { return engine_ ? engine_->options().skip_idle : true; }

template <class Done>
void Engine::run(Done&& done) {
  begin_run();
  if (options_.skip_idle) {
    while (!done()) skip_step();
  } else {
    while (!done()) no_skip_step();
  }
}

}  // namespace lvbrt::sim
