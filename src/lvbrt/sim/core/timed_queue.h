#pragma once
// Bounded FIFO between components (tni-simulator.md §2.2): an entry pushed in cycle t becomes
// visible at t + d (d >= 1), which gives two-phase semantics without rise/fall calls: nothing
// a component does in cycle t can be seen by another component in the same cycle.

#include <cassert>
#include <cstdint>
#include <vector>

#include "lvbrt/sim/core/component.h"
#include "lvbrt/sim/core/engine.h"
#include "lvbrt/sim/core/time.h"

namespace lvbrt::sim {

/// Ring buffer of (ready cycle, value). Ready cycles must not decrease (FIFO order); the
/// consumer, when set, is woken for each entry's ready cycle, or, when it named a port, told
/// of the entry (Component::on_input) and left to wake itself.
template <class T>
class TimedQueue {
 public:
  explicit TimedQueue(std::size_t capacity = 1, Cycle delay = 1)
      : slots_(capacity), capacity_(capacity), delay_(delay) {
    assert(capacity >= 1 && delay >= 1);
  }

  /// The component that pops this queue; it is woken when an entry becomes visible, or with a
  /// port told which queue and when instead (Component::on_input), so that it can skip the
  /// wakes it does not need (an L2 blocked on full MSHRs, an L1 whose owner ticks it).
  void set_consumer(Component* c, std::uint32_t port = kNoPort) { consumer_ = c, port_ = port; }
  static constexpr std::uint32_t kNoPort = 0xffffffffu;

  std::size_t capacity() const { return capacity_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool can_push() const { return size_ < capacity_; }
  Cycle delay() const { return delay_; }

  /// Pushes at cycle `now`; visible from now + delay. Precondition: can_push().
  void push(Cycle now, const T& value) { push_ready(now + delay_, value); }

  /// Pushes with an explicit ready cycle (>= the last entry's). Precondition: can_push().
  void push_ready(Cycle ready, const T& value) {
    assert(can_push());
    assert(size_ == 0 || ready >= back_ready_);
    // Wrap by compare, not %: a division per push/pop was a measurable cost.
    std::size_t tail = head_ + size_;
    if (tail >= capacity_) tail -= capacity_;
    Slot& s = slots_[tail];
    s.ready = ready;
    s.value = value;
    ++size_;
    back_ready_ = ready;
    notify(ready);
  }

  /// True when the head entry is visible at cycle now.
  bool ready(Cycle now) const { return size_ != 0 && slots_[head_].ready <= now; }
  /// Ready cycle of the head entry, kNever when empty.
  Cycle next_ready() const { return size_ ? slots_[head_].ready : kNever; }

  const T& front() const {
    assert(size_);
    return slots_[head_].value;
  }
  /// Pops what a consumer busy for f(value, cycle) >= 1 cycles with each entry takes without a
  /// gap from cycle `at`: the head if it is ready at `at`, then each next entry if it is
  /// ready by its turn (the cycle the one before it ends). Calls f(value, cycle) for each, in
  /// order, and returns the cycle after the last one's (`at` when the head is not ready). f
  /// must not push to or pop this queue; the loop keeps the ring's position in locals, which
  /// the stores f makes cannot alias.
  template <class F>
  Cycle take_run(Cycle at, F&& f) {
    const Slot* slots = slots_.data();
    const std::size_t capacity = capacity_;
    std::size_t head = head_, size = size_;
    while (size != 0 && slots[head].ready <= at) {
      at += f(slots[head].value, at);
      --size;
      if (++head == capacity) head = 0;
    }
    head_ = head, size_ = size;
    return at;
  }

  T pop() {
    assert(size_);
    T v = slots_[head_].value;
    if (++head_ == capacity_) head_ = 0;
    --size_;
    return v;
  }

 private:
  void notify(Cycle ready) {
    if (!consumer_) return;
    if (port_ == kNoPort)
      consumer_->wake(ready);
    else
      consumer_->on_input(port_, ready);
  }

  struct Slot {
    Cycle ready = 0;
    T value{};
  };
  std::vector<Slot> slots_;
  // slots_.size(), kept: the vector's size is a division by sizeof(Slot) (24 bytes for a
  // ParkedRun), and every push and pop wraps with it.
  std::size_t capacity_;
  std::size_t head_ = 0, size_ = 0;
  Cycle back_ready_ = 0;
  Cycle delay_;
  Component* consumer_ = nullptr;
  std::uint32_t port_ = kNoPort;
};

}  // namespace lvbrt::sim
