#pragma once
// DRAM request schedulers, chosen by name (style-examples.md §5.5). A scheduler decides which
// queued request an idle bank serves next; the command-level timing is the channel's. It is
// called once per request, never per cycle; still, the channel calls the registered ones'
// choice inline (their kind() says which), as a virtual call in the assignment loop costs the
// loop its registers. A scheduler of kind kOther is called through pick().

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace lvbrt::sim {

/// A request waiting for a bank, in the bank's queue (oldest first).
struct QueuedRequest {
  std::uint32_t row;
  int slot;  ///< the channel's handle for the request
};

inline constexpr std::uint32_t kNoRow = 0xffffffffu;

/// Which choice DramScheduler::pick() makes, for the channel's inline call.
enum class SchedulerKind : std::uint8_t { kOther, kFrFcfs, kFcfs };

/// First-ready FCFS (Rixner et al. 2000; GPGPU-Sim `gpgpu_dram_scheduler 1`): an idle bank
/// takes the oldest request to its open row, else its oldest request. A bank therefore drains
/// its open row before switching, as tni-simulator.md §1.4 describes.
inline int first_ready_fcfs_pick(std::span<const QueuedRequest> bank_queue, std::uint32_t open_row) {
  for (std::size_t i = 0; i < bank_queue.size(); ++i)
    if (bank_queue[i].row == open_row) return static_cast<int>(i);
  return 0;
}

/// Strict arrival order across the channel: only the oldest request may start, and only when
/// its bank is idle; everything behind it waits.
inline int fcfs_pick(bool holds_channel_oldest) { return holds_channel_oldest ? 0 : -1; }

class DramScheduler {
 public:
  explicit DramScheduler(SchedulerKind kind = SchedulerKind::kOther) : kind_(kind) {}
  virtual ~DramScheduler() = default;
  /// The choice pick() makes when it is one of the inline ones above (kOther: its own).
  SchedulerKind kind() const { return kind_; }
  /// Index into `bank_queue` (the idle bank's waiting requests, oldest first, never empty) of
  /// the request the bank serves next; -1 to leave the bank idle. `open_row` is the bank's
  /// open row (kNoRow when closed); `holds_channel_oldest` says whether the bank's oldest
  /// request is the oldest waiting in the whole channel.
  virtual int pick(std::span<const QueuedRequest> bank_queue, std::uint32_t open_row, bool holds_channel_oldest) const = 0;

 private:
  SchedulerKind kind_;
};

/// The registered names ("frfcfs", "fcfs").
std::vector<std::string> scheduler_names();
/// The scheduler called `name`; nullptr for an unknown name.
std::unique_ptr<DramScheduler> make_scheduler(const std::string& name);

}  // namespace lvbrt::sim
