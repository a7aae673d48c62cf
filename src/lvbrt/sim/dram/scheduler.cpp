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
  int pick(std::span<const QueuedRequest> bank_queue, std::uint32_t open_row, bool) const override {
    for (std::size_t i = 0; i < bank_queue.size(); ++i)
      if (bank_queue[i].row == open_row) return static_cast<int>(i);
    return 0;
  }
};

// Strict arrival order across the channel: only the oldest request may start, and only when
// its bank is idle; everything behind it waits.
class Fcfs final : public DramScheduler {
 public:
  int pick(std::span<const QueuedRequest>, std::uint32_t, bool holds_channel_oldest) const override {
    return holds_channel_oldest ? 0 : -1;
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
