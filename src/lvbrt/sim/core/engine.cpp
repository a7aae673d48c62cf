#include "lvbrt/sim/core/engine.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <sstream>

namespace lvbrt::sim {

void Engine::add(Component& c) {
  c.engine_ = this;
  c.slot_ = components_.size();
  components_.push_back(&c);
  next_.push_back(kNeverPs);
  next_cycle_.push_back(kNever);
  period_.push_back(c.clock().period_ps());
  one_clock_ = std::all_of(period_.begin(), period_.end(), [&](Ps p) { return p == period_.front(); });
  last_.push_back(kNever);
}

bool Engine::any_busy() const {
  const auto busy = [](const Component* c) { return c->busy(); };
  return std::any_of(components_.begin(), components_.end(), busy) || std::any_of(passive_.begin(), passive_.end(), busy);
}

void Engine::run_until_idle() {
  run([this] { return !any_busy(); });
}

// Re-reads every component's next cycle: setup code (tests, drivers) may have changed state
// between runs without going through a queue.
void Engine::begin_run() {
  min_ = kNeverPs;
  for (std::size_t i = 0; i < components_.size(); ++i) {
    Cycle c = components_[i]->next_active();
    if (last_[i] != kNever && c != kNever && c <= last_[i]) c = last_[i] + 1;
    next_[i] = std::min(next_[i], components_[i]->clock().ps(c));
    if (last_[i] != kNever && next_[i] != kNeverPs && next_[i] <= last_[i] * period_[i])
      next_[i] = (last_[i] + 1) * period_[i];
    next_cycle_[i] = next_[i] == kNeverPs ? kNever : next_[i] / period_[i];
    min_ = std::min(min_, next_[i]);
  }
  last_progress_ = now_;
  started_ = true;
}

void Engine::check_watchdog(Ps t) {
  if (t - last_progress_ <= options_.watchdog_ps) return;
  // Long idle stretches (a trace with a gap) are not a hang: only busy components count.
  if (!any_busy()) {
    last_progress_ = t;
    return;
  }
  std::ostringstream why;
  why << "watchdog: no progress for " << (t - last_progress_) << " ps (limit " << options_.watchdog_ps
      << " ps) at t = " << t << " ps";
  fail(why.str());
}

bool Engine::skip_step() {
  const Ps t = min_;
  if (t == kNeverPs) fail("deadlock: components are busy but none has work scheduled at t = " + std::to_string(now_) + " ps");
  if (t - last_progress_ > options_.watchdog_ps) check_watchdog(t);
  now_ = t;
  ++steps_;
  min_ = kNeverPs;  // from here the earliest due time this step sets (ticks and wakes)
  // Wakes raised during this pass are strictly later than t; the next step's time is taken
  // afterwards (unless the shortcut below applies) in a separate pass, a plain minimum over one
  // array that the compiler vectorizes.
  // Which components are due is gathered as bit masks first (a branch per component
  // mispredicted often); ticking them in index order keeps the list order.
  const std::size_t n = components_.size();
  for (std::size_t base = 0; base < n; base += 64) {
    std::uint64_t due = 0;
    const std::size_t end = std::min(n, base + 64);
    for (std::size_t i = base; i < end; ++i) due |= static_cast<std::uint64_t>(next_[i] <= t) << (i - base);
    for (; due != 0; due &= due - 1) {
      const std::size_t i = base + static_cast<std::size_t>(std::countr_zero(due));
      // Due times are edges of the component's clock, normally exactly t; the division is only
      // the fallback for a wake that named a past cycle.
      const Cycle c = next_[i] == t ? next_cycle_[i] : t / period_[i];
      components_[i]->tick(c);
      ++ticks_;
      last_[i] = c;
      Cycle nc = components_[i]->next_active();
      if (nc <= c) nc = c + 1;
      next_cycle_[i] = nc;
      next_[i] = nc == kNever ? kNeverPs : nc * period_[i];
      min_ = std::min(min_, next_[i]);
    }
  }
  // With one clock every due time is an edge, and those this step did not set are later than
  // t, so none is before t + period: a due time set there is the minimum, no pass needed.
  if (one_clock_ && min_ == t + period_.front()) return true;
  Ps next = kNeverPs;
  for (const Ps p : next_) next = std::min(next, p);
  min_ = next;
  return true;
}

bool Engine::no_skip_step() {
  // The next edge of any clock after the last step (or 0 for the first).
  Ps t = kNeverPs;
  for (std::size_t i = 0; i < components_.size(); ++i) {
    const Ps edge = last_[i] == kNever ? 0 : (last_[i] + 1) * period_[i];
    t = std::min(t, edge);
  }
  if (t == kNeverPs) fail("no components");
  check_watchdog(t);
  now_ = t;
  ++steps_;
  for (std::size_t i = 0; i < components_.size(); ++i) {
    const Ps edge = last_[i] == kNever ? 0 : (last_[i] + 1) * period_[i];
    if (edge != t) continue;
    const Cycle c = t / period_[i];
    components_[i]->tick(c);
    ++ticks_;
    last_[i] = c;
  }
  // Keep the skip-mode bookkeeping valid in case the mode is switched between runs.
  for (auto& v : next_) v = kNeverPs;
  for (auto& v : next_cycle_) v = kNever;
  min_ = kNeverPs;
  return true;
}

std::string Engine::dump() const {
  std::ostringstream os;
  os << "engine: t = " << now_ << " ps, " << steps_ << " steps, " << ticks_ << " ticks\n";
  const auto line = [&os](const std::string& label, const Component& c) {
    const Cycle na = c.next_active();
    os << label << c.name() << ": next_active " << (na == kNever ? std::string("never") : std::to_string(na))
       << (c.busy() ? ", busy" : ", idle") << "\n  ";
    c.dump(os);
    os << '\n';
  };
  for (std::size_t i = 0; i < components_.size(); ++i) line("[" + std::to_string(i) + "] ", *components_[i]);
  for (const Component* c : passive_) line("[ticked by its owner] ", *c);
  return os.str();
}

void Engine::fail(const std::string& why) const { throw SimulationError(why + "\n" + dump()); }

}  // namespace lvbrt::sim
