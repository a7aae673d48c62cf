#pragma once
// The unit of simulation (tni-simulator.md §2.2): something that is ticked at edges of its
// clock and says when it next has work, so the engine can jump over idle stretches.

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <utility>

#include "lvbrt/sim/core/time.h"

namespace lvbrt::sim {

class Engine;

/// A clocked block. Contract:
/// - tick(c) does the work due in cycle c of the component's clock. A tick in a cycle with
///   no work must change nothing, because `--no-skip` ticks every cycle and must give the
///   same results as idle skipping.
/// - next_active() is the earliest cycle after the last tick at which tick() may do
///   something, kNever when the component waits only on others.
/// - Anything that gives a component new work from outside (a queue push, a facade call)
///   must call wake() with the cycle at which the work becomes visible, strictly later than
///   the caller's present, so no component sees another's effect in the same cycle.
/// - busy() is true while it holds outstanding work (requests, queue entries); the engine's
///   watchdog and the end-of-run checks use it.
class Component {
 public:
  Component(std::string name, ClockDomain clock) : name_(std::move(name)), clock_(clock) {}
  virtual ~Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  virtual void tick(Cycle now) = 0;
  virtual Cycle next_active() const = 0;
  virtual bool busy() const = 0;
  /// One or more lines describing the state, for the watchdog's dump.
  virtual void dump(std::ostream& os) const = 0;
  /// Called, instead of the wake, when an entry is pushed to a queue that names this
  /// component as consumer with a port (TimedQueue::set_consumer(c, port)): the component
  /// wakes itself for the entry's ready cycle when it needs to, and one serving many queues
  /// (the L2) can keep each queue's head without looking at them all. A component that names
  /// a port overrides this.
  virtual void on_input(std::uint32_t port, Cycle ready) {
    (void)port, (void)ready;
  }

  const std::string& name() const { return name_; }
  const ClockDomain& clock() const { return clock_; }

  /// Tells the engine that there is work at cycle c (defined in engine.h).
  inline void wake(Cycle c);

 protected:
  /// Marks forward progress (a request answered, a command issued) for the watchdog.
  inline void note_progress();
  /// False under `--no-skip`: composite components then tick their parts every cycle too,
  /// so the reference mode also checks their next-active bookkeeping.
  inline bool skip_idle() const;

 private:
  friend class Engine;
  std::string name_;
  ClockDomain clock_;
  Engine* engine_ = nullptr;
  std::size_t slot_ = 0;
};

}  // namespace lvbrt::sim
