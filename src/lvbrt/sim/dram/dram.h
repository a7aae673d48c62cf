#pragma once
// The DRAM facade (style-examples.md §5.6): can_accept, enqueue, a completion callback and
// the engine's tick. Channels, banks and schedulers stay behind it. Depends on sim/core only.

#include <memory>
#include <string>
#include <vector>

#include "lvbrt/sim/core/component.h"
#include "lvbrt/sim/core/memory_port.h"
#include "lvbrt/sim/core/stats.h"
#include "lvbrt/sim/dram/address_map.h"
#include "lvbrt/sim/dram/dram_channel.h"
#include "lvbrt/sim/dram/dram_config.h"

namespace lvbrt::sim {

/// All channels of one memory. Statistics are registered under `prefix` ("dram"):
/// dram.ch<N>.{reads, writes, row_hits, row_misses, row_conflicts, activates, precharges,
/// refreshes, bytes, bus_busy_cycles, latency}, and after finalize() the gauges
/// dram.ch<N>.{bandwidth_gbps, bus_utilization, latency_mean_cycles, latency_p99_cycles} plus
/// dram.total.*.
class Dram final : public Component, public MemoryPort {
 public:
  /// Throws std::invalid_argument when the configuration is invalid (validate() message).
  Dram(const DramConfig& config, ClockDomain clock, StatsRegistry& stats, const std::string& prefix = "dram");
  ~Dram() override;

  // MemoryPort
  std::uint16_t add_client(MemoryClient& client) override;
  bool can_accept(std::uint64_t addr, std::uint16_t client) override;
  void enqueue(const MemRequest& r, Ps now) override;

  // Component
  void tick(Cycle now) override;
  Cycle next_active() const override { return next_; }
  bool busy() const override;
  void dump(std::ostream& os) const override;

  /// Writes the derived gauges for a run that lasted until `end` (bandwidth = bytes / time).
  void finalize(Ps end);

  const DramConfig& config() const { return config_; }
  const DerivedTiming& derived() const { return derived_; }
  const AddressMap& address_map() const { return map_; }
  std::size_t channel_count() const { return channels_.size(); }
  /// Records every command of channel `ch` into `log` (tests).
  void set_command_log(std::size_t ch, std::vector<CommandRecord>* log) { channels_[ch].set_command_log(log); }

 private:
  DramConfig config_;
  DerivedTiming derived_;
  AddressMap map_;
  std::unique_ptr<DramScheduler> scheduler_;
  StatsRegistry& stats_;
  std::string prefix_;
  std::vector<DramChannel> channels_;
  // channels_[i].next_active(), kept next to each other so a tick finds the due channels with
  // one branch-free pass instead of a mispredicted test per channel. Padded with kNever to
  // whole groups of DramChannel::kBankGroup, so the passes have fixed-width inner loops.
  std::vector<Cycle> channel_next_;
  // channels_.size() and channel_next_.size(), kept: the tick's bounds are then one load each.
  std::size_t channel_count_ = 0, padded_channels_ = 0;
  std::vector<MemoryClient*> clients_;
  // Per channel, the clients it refused that wait for on_space: client_words_ words of bits,
  // bit c for client c. Only a slot freed in the channel that refused a client can turn its
  // retry into an acceptance (a client retries only when told, and a refused retry changes
  // nothing), so only that channel's frees tell it; the notified clients wake at the same
  // cycles as when every free told every waiting client, and only the retries that were
  // bound to be refused are gone. This holds when the DRAM ticks after its clients in a time
  // step (MemorySystem's order; memory_system.cpp says why). A free tells only as many of
  // them as the channel has free slots (Dram::tick says why).
  std::vector<std::uint64_t> refused_;
  // Bit i % 64 of word i / 64: channel i has refused clients waiting, so a free there has
  // clients to tell (most frees have none).
  std::vector<std::uint64_t> refusing_;
  std::vector<std::uint64_t> to_notify_;  // the clients to tell in this tick (client_words_ words)
  std::size_t client_words_ = 0;
  std::vector<DramCompletion> done_;  // this tick's announcements, in channel order
  Cycle next_ = kNever;
};

}  // namespace lvbrt::sim
