#include "lvbrt/sim/memsys/memory_system.h"

#include <algorithm>

namespace lvbrt::sim {

namespace {

// The watchdog is there to catch hangs, so it never fires on a stretch the configuration
// itself can make quiet (MemoryConfig::quiet_stretch_ps), with room to spare.
EngineOptions engine_options(const MemoryConfig& config, ClockDomain core) {
  return {config.skip_idle, std::max(config.watchdog_cycles * core.period_ps(), 4 * config.quiet_stretch_ps())};
}

}  // namespace

MemorySystem::MemorySystem(const MemoryConfig& config)
    : config_(config),
      core_(ClockDomain::from_mhz(config.core_mhz)),
      dram_clock_(ClockDomain::from_mhz(config.dram_mhz)),
      engine_(engine_options(config, core_)) {
  dram_ = std::make_unique<Dram>(config.dram, dram_clock_, stats_, "dram");
  for (std::size_t t = 0; t < config.units.size(); ++t) {
    const UnitTypeMemory& u = config.units[t];
    l2s_.push_back(std::make_unique<L2Cache>("l2." + u.name, core_, u.l2, CacheCounters::registered(stats_, "l2." + u.name),
                                             *dram_, config.hop_latency));
    const CacheCounters l1_counters = CacheCounters::registered(stats_, "l1." + u.name);
    for (std::uint32_t i = 0; i < u.count; ++i) {
      l1s_.push_back(std::make_unique<L1Cache>("l1." + u.name + "[" + std::to_string(i) + "]", core_, u.l1, l1_counters,
                                               config.hop_latency));
      unit_type_.push_back(t);
      l2s_.back()->attach(*l1s_.back());
    }
  }
  // The units tick their own L1s (L1Cache::set_owner; the trace front end does): the engine
  // then has a handful of components instead of one more per unit.
  for (auto& l1 : l1s_) engine_.add_passive(*l1);
  for (auto& l2 : l2s_) engine_.add(*l2);
  // The DRAM ticks after its clients in a time step: only then is telling a refused L2 of
  // room only when its own channel frees a slot (Dram's refused_) the per-cycle result. A
  // client ticking after the DRAM could retry in the very step its channel frees, after a
  // notice from another channel, one cycle before the notice it now gets.
  engine_.add(*dram_);
}

MemorySystem::~MemorySystem() = default;

bool MemorySystem::quiescent() const {
  return std::none_of(l1s_.begin(), l1s_.end(), [](const auto& c) { return c->busy(); }) &&
         std::none_of(l2s_.begin(), l2s_.end(), [](const auto& c) { return c->busy(); }) && !dram_->busy();
}

void MemorySystem::finalize(Ps end) {
  dram_->finalize(end);
  for (const char* level : {"l1", "l2"})
    for (const UnitTypeMemory& u : config_.units) {
      const std::string p = std::string(level) + "." + u.name + ".";
      const double acc = static_cast<double>(stats_.value(p + "accesses"));
      stats_.gauge(p + "hit_rate", "hits / accesses") = acc > 0 ? static_cast<double>(stats_.value(p + "hits")) / acc : 0;
    }
  stats_.gauge("time.core_cycles", "simulated core cycles") = static_cast<double>(end) / static_cast<double>(core_.period_ps());
  stats_.gauge("time.dram_cycles", "simulated DRAM cycles") = static_cast<double>(end) / static_cast<double>(dram_clock_.period_ps());
  stats_.gauge("time.seconds", "simulated seconds") = static_cast<double>(end) * 1e-12;
}

}  // namespace lvbrt::sim
