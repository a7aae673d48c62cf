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

/// A request waiting in a channel's queue, oldest first.
struct QueuedRequest {
  std::uint32_t bank;
  std::uint32_t row;
};

inline constexpr std::uint32_t kNoRow = 0xffffffffu;

class DramScheduler {
 public:
  virtual ~DramScheduler() = default;
  /// Index into `queue` (oldest first) of the request that idle `bank`, whose open row is
  /// `open_row` (kNoRow when closed), serves next; -1 to leave the bank idle.
  virtual int pick(std::span<const QueuedRequest> queue, std::uint32_t bank, std::uint32_t open_row) const = 0;
};

/// The registered names ("frfcfs", "fcfs").
std::vector<std::string> scheduler_names();
/// The scheduler called `name`; nullptr for an unknown name.
std::unique_ptr<DramScheduler> make_scheduler(const std::string& name);

}  // namespace lvbrt::sim
