#include "lvbrt/sim/dram/scheduler.h"

#include <functional>
#include <utility>

namespace lvbrt::sim {
namespace {

// First-ready FCFS (Rixner et al. 2000; GPGPU-Sim `gpgpu_dram_scheduler 1`): an idle bank
// takes the oldest request to its open row, else its oldest request. A bank therefore drains
// its open row before switching, as tni-simulator.md §1.4 describes.
class FrFcfs final : public DramScheduler {
 public:
  int pick(std::span<const QueuedRequest> queue, std::uint32_t bank, std::uint32_t open_row) const override {
    int oldest = -1;
    for (std::size_t i = 0; i < queue.size(); ++i) {
      if (queue[i].bank != bank) continue;
      if (queue[i].row == open_row) return static_cast<int>(i);
      if (oldest < 0) oldest = static_cast<int>(i);
    }
    return oldest;
  }
};

// Strict arrival order across the channel: only the oldest request may start, and only when
// its bank is idle; everything behind it waits.
class Fcfs final : public DramScheduler {
 public:
  int pick(std::span<const QueuedRequest> queue, std::uint32_t bank, std::uint32_t) const override {
    return !queue.empty() && queue[0].bank == bank ? 0 : -1;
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
