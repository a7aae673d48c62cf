#pragma once
// Test helpers for sim/dram: a driver component that feeds a Dram in request order as fast
// as it accepts, and records when each request completes and when that was announced.

#include <cstdint>
#include <map>
#include <ostream>
#include <vector>

#include "lvbrt/sim/core/engine.h"
#include "lvbrt/sim/dram/dram.h"

namespace lvbrt::sim::testing {

/// Byte address of (bank, row, atom column) on channel 0 of a 1-channel default map
/// (RRRR.RRRRRRRR.RRBBBCCC.CCCSSSSS: 5 byte bits, 6 column bits, 3 bank bits, row above).
inline std::uint64_t addr_of(const AddressMap& m, std::uint32_t bank, std::uint32_t row, std::uint32_t col = 0) {
  const std::uint32_t s = m.byte_bits(), c = m.column_bits(), b = m.bank_bits();
  return (std::uint64_t{row} << (s + c + b)) | (std::uint64_t{bank} << (s + c)) | (std::uint64_t{col} << s);
}

class DramDriver final : public Component, public MemoryClient {
 public:
  struct Item {
    Cycle not_before;
    std::uint64_t addr;
    std::uint32_t bytes;
    bool write;
  };
  DramDriver(Dram& dram, std::vector<Item> items) : Component("driver", dram.clock()), dram_(dram), items_(std::move(items)) {
    client_ = dram.add_client(*this);
  }
  void tick(Cycle now) override {
    now_ = now;
    ticked_ = true;
    while (!waiting_ && next_ < items_.size() && items_[next_].not_before <= now) {
      const Item& it = items_[next_];
      if (!dram_.can_accept(it.addr, client_)) {
        waiting_ = true;
        break;
      }
      dram_.enqueue({next_, it.addr, it.bytes, it.write, client_}, clock().ps(now));
      enqueued_at_[next_] = now;
      ++next_;
    }
  }
  // Completions are announced early (MemoryPort::on_complete): like a cache, the driver holds
  // the data in flight, busy until the last completion cycle it was told of has been ticked,
  // so a run ends when the last data lands.
  Cycle next_active() const override {
    const Cycle landing = landing_ > now_ ? landing_ : kNever;
    if (waiting_ || next_ == items_.size()) return landing;
    return std::min(landing, ticked_ ? std::max(items_[next_].not_before, now_ + 1) : items_[next_].not_before);
  }
  bool busy() const override { return done_.size() < items_.size() || landing_ > now_; }
  void dump(std::ostream& os) const override { os << "sent " << next_ << ", done " << done_.size(); }
  void on_complete(std::uint64_t id, Ps t) override {
    ++answers_[id];
    const Cycle lands = clock().cycle_at_or_after(t);
    done_[id] = lands;
    announced_at_[id] = clock().cycle_at_or_after(engine_->now());
    order_.push_back(id);
    landing_ = std::max(landing_, lands);
    wake(lands);
  }
  void on_space(Ps t) override {
    waiting_ = false;
    wake(clock().cycle_after(t));
  }

  std::map<std::uint64_t, Cycle> done_;        // completion cycle per request index
  std::map<std::uint64_t, Cycle> enqueued_at_;  // cycle the driver enqueued it
  std::map<std::uint64_t, Cycle> announced_at_;  // cycle of the on_complete call
  std::map<std::uint64_t, int> answers_;
  std::vector<std::uint64_t> order_;            // announcement order
  const Engine* engine_ = nullptr;              // for announced_at_

 private:
  Dram& dram_;
  std::vector<Item> items_;
  std::uint16_t client_ = 0;
  std::size_t next_ = 0;
  bool waiting_ = false, ticked_ = false;
  Cycle now_ = 0, landing_ = 0;
};

/// One-channel DRAM, its driver and an engine; records channel 0's commands.
struct DramBench {
  StatsRegistry stats;
  Dram dram;
  DramDriver driver;
  Engine engine;
  std::vector<CommandRecord> log;

  DramBench(const DramConfig& cfg, std::vector<DramDriver::Item> items, bool skip = true)
      : dram(cfg, ClockDomain(1000), stats), driver(dram, std::move(items)), engine(EngineOptions{skip, 1'000'000'000}) {
    dram.set_command_log(0, &log);
    driver.engine_ = &engine;
    engine.add(driver);
    engine.add(dram);
  }
  void run() { engine.run_until_idle(); }
  std::vector<CommandRecord> commands(DramCommand kind) const {
    std::vector<CommandRecord> out;
    for (const auto& c : log)
      if (c.command == kind) out.push_back(c);
    return out;
  }
};

inline DramConfig one_channel() {
  DramConfig c;
  c.channels = 1;
  return c;
}

}  // namespace lvbrt::sim::testing
