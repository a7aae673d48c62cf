#pragma once
// DRAM request schedulers, chosen by name (style-examples.md §5.5). A scheduler decides which
// queued request an idle bank serves next; the command-level timing is the channel's. It is
// called once per request, never per cycle, so a virtual call is fine here.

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

class DramScheduler {
 public:
  virtual ~DramScheduler() = default;
  /// Index into `bank_queue` (the idle bank's waiting requests, oldest first, never empty) of
  /// the request the bank serves next; -1 to leave the bank idle. `open_row` is the bank's
  /// open row (kNoRow when closed); `holds_channel_oldest` says whether the bank's oldest
  /// request is the oldest waiting in the whole channel.
  virtual int pick(std::span<const QueuedRequest> bank_queue, std::uint32_t open_row, bool holds_channel_oldest) const = 0;
};

/// The registered names ("frfcfs", "fcfs").
std::vector<std::string> scheduler_names();
/// The scheduler called `name`; nullptr for an unknown name.
std::unique_ptr<DramScheduler> make_scheduler(const std::string& name);

}  // namespace lvbrt::sim
