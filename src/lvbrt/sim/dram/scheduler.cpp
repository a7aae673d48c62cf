#include "lvbrt/sim/dram/scheduler.h"

#include <functional>
#include <utility>

namespace lvbrt::sim {
namespace {

// The two registered schedulers; their choice is the inline one of scheduler.h, which the
// channel calls directly (kind()).
class FrFcfs final : public DramScheduler {
 public:
  FrFcfs() : DramScheduler(SchedulerKind::kFrFcfs) {}
  int pick(std::span<const QueuedRequest> bank_queue, std::uint32_t open_row, bool) const override {
    return first_ready_fcfs_pick(bank_queue, open_row);
  }
};

class Fcfs final : public DramScheduler {
 public:
  Fcfs() : DramScheduler(SchedulerKind::kFcfs) {}
  int pick(std::span<const QueuedRequest>, std::uint32_t, bool holds_channel_oldest) const override {
    return fcfs_pick(holds_channel_oldest);
  }
};

using Factory = std::function<std::unique_ptr<DramScheduler>()>;
const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> kRegistry{
      {"frfcfs", [] { return std::make_unique<FrFcfs>(); }},
      {"fcfs", [] { return std::make_unique<Fcfs>(); }},
  };
  return kRegistry;
}

}  // namespace

std::vector<std::string> scheduler_names() {
  std::vector<std::string> out;
  for (const auto& [name, factory] : registry()) out.push_back(name);
  return out;
}

std::unique_ptr<DramScheduler> make_scheduler(const std::string& name) {
  for (const auto& [n, factory] : registry())
    if (n == name) return factory();
  return nullptr;
}

}  // namespace lvbrt::sim
