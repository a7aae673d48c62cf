#include "lvbrt/sim/dram/dram.h"

#include <algorithm>
#include <bit>
#include <ostream>
#include <stdexcept>
#include <utility>

#include "lvbrt/sim/core/engine.h"

namespace lvbrt::sim {

std::string DramConfig::validate() const {
  auto positive = [](std::uint32_t v) { return v != 0; };
  if (!positive(channels)) return "channels: must be at least 1";
  if (!positive(chips_per_channel)) return "chips_per_channel: must be at least 1";
  if (!positive(bus_bytes_per_chip)) return "bus_bytes_per_chip: must be at least 1";
  if (!positive(data_command_ratio)) return "data_command_ratio: must be at least 1";
  if (burst_length == 0 || burst_length % data_command_ratio != 0)
    return "burst_length: must be a positive multiple of data_command_ratio";
  if (!make_scheduler(scheduler)) {
    std::string names;
    for (const auto& n : scheduler_names()) names += (names.empty() ? "" : ", ") + n;
    return "scheduler: unknown scheduler '" + scheduler + "' (known: " + names + ")";
  }
  if (sched_queue == 0 || sched_queue > 4096) return "sched_queue: must be between 1 and 4096";
  if ((timing.nbk & (timing.nbk - 1)) != 0) return "timing.nbk: must be a power of two";
  if (timing.nbk > 64) return "timing.nbk: must be at most 64";  // the channel keeps banks in 64-bit masks
  for (const TimingParam& p : timing_params())
    if (timing.*p.member < p.min) return std::string("timing.") + p.name + ": must be at least " + std::to_string(p.min);
  if (refresh && (timing.tREFI == 0 || timing.tRFC == 0)) return "refresh: needs timing.tREFI and timing.tRFC above 0";
  if (refresh) {
    // A refresh due stops new commands until its banks reopen, and the next one is due tREFI
    // after it: an interval shorter than a request's worst path (a line of the largest size
    // the caches allow, 4096 B) could starve every request for good.
    const DerivedTiming d = derive_timing(timing, burst_length, data_command_ratio, bus_bytes_per_chip, chips_per_channel);
    const std::uint64_t window = worst_request_cycles(timing, d, (4096 + d.atom_bytes - 1) / d.atom_bytes);
    if (timing.tREFI <= window)
      return "timing.tREFI: must be longer than " + std::to_string(window) +
             " DRAM cycles (a request's worst path: the other timing parameters added up), or refreshes can starve every request";
  }
  try {
    AddressMap check(channels, channel_bit, map, timing.nbk);
  } catch (const std::invalid_argument& e) {
    return std::string(e.what()).rfind("map", 0) == 0 ? e.what() : std::string("map: ") + e.what();
  }
  return {};
}

double DramConfig::peak_bytes_per_cycle() const {
  const DerivedTiming d = derive_timing(timing, burst_length, data_command_ratio, bus_bytes_per_chip, chips_per_channel);
  return static_cast<double>(d.atom_bytes) / static_cast<double>(d.col_to_col);
}

namespace {
const DramConfig& checked(const DramConfig& c) {
  if (std::string why = c.validate(); !why.empty()) throw std::invalid_argument("dram." + why);
  return c;
}
}  // namespace

Dram::Dram(const DramConfig& config, ClockDomain clock, StatsRegistry& stats, const std::string& prefix)
    : Component(prefix, clock),
      config_(checked(config)),
      derived_(derive_timing(config.timing, config.burst_length, config.data_command_ratio, config.bus_bytes_per_chip,
                             config.chips_per_channel)),
      map_(config.channels, config.channel_bit, config.map, config.timing.nbk),
      scheduler_(make_scheduler(config.scheduler)),
      stats_(stats),
      prefix_(prefix) {
  channels_.reserve(config.channels);
  for (std::uint32_t i = 0; i < config.channels; ++i) {
    const std::string p = prefix + ".ch" + std::to_string(i) + ".";
    ChannelStats s{&stats.counter(p + "reads", "read requests served"),
                   &stats.counter(p + "writes", "write requests served"),
                   &stats.counter(p + "row_hits", "requests that found their row open"),
                   &stats.counter(p + "row_misses", "requests that found the bank closed"),
                   &stats.counter(p + "row_conflicts", "requests that found another row open"),
                   &stats.counter(p + "activates", "ACT commands"),
                   &stats.counter(p + "precharges", "PRE commands"),
                   &stats.counter(p + "refreshes", "REF commands"),
                   &stats.counter(p + "bytes", "bytes moved on the data bus"),
                   &stats.counter(p + "bus_busy_cycles", "DRAM cycles the data bus carried data"),
                   &stats.histogram(p + "latency", "DRAM cycles from arrival to data complete")};
    channels_.emplace_back(config_, derived_, *scheduler_, s);
  }
  next_ = kNever;
  for (const auto& ch : channels_) {
    channel_next_.push_back(ch.next_active());
    next_ = std::min(next_, ch.next_active());
  }
  refusing_.assign((channels_.size() + 63) / 64, 0);
  const std::size_t group = DramChannel::kBankGroup;
  channel_next_.resize((channels_.size() + group - 1) / group * group, kNever);
  channel_count_ = channels_.size();
  padded_channels_ = channel_next_.size();
}

Dram::~Dram() = default;

std::uint16_t Dram::add_client(MemoryClient& client) {
  clients_.push_back(&client);
  const std::size_t words = (clients_.size() + 63) / 64;
  if (words != client_words_) {  // one more word per channel; the bits set so far are kept
    std::vector<std::uint64_t> wider(channels_.size() * words, 0);
    for (std::size_t ch = 0; ch < channels_.size(); ++ch)
      for (std::size_t w = 0; w < client_words_; ++w) wider[ch * words + w] = refused_[ch * client_words_ + w];
    refused_ = std::move(wider);
    client_words_ = words;
    to_notify_.assign(words, 0);
  }
  return static_cast<std::uint16_t>(clients_.size() - 1);
}

bool Dram::can_accept(std::uint64_t addr, std::uint16_t client) {
  const std::size_t ch = map_.channel(addr);
  if (channels_[ch].can_accept()) return true;
  if (client < clients_.size()) {
    refused_[ch * client_words_ + client / 64] |= std::uint64_t{1} << (client % 64);
    refusing_[ch / 64] |= std::uint64_t{1} << (ch % 64);
  }
  return false;
}

void Dram::enqueue(const MemRequest& r, Ps now) {
  const DramLocation loc = map_.decode(r.addr);
  const Cycle visible = clock().cycle_after(now);
  DramChannel& ch = channels_[loc.channel];
  ch.enqueue(r.id, r.client, loc.bank, loc.row, r.bytes, r.write, visible, skip_idle());
  // The channel is due at `visible` or earlier, or (a request it queued at once) when it was
  // due before.
  const Cycle due = ch.next_active();
  channel_next_[loc.channel] = due;
  next_ = std::min(next_, due);
  if (due <= visible) wake(visible);
}

void Dram::tick(Cycle now) {
  constexpr std::size_t kGroup = DramChannel::kBankGroup;
  bool freed = false;
  // The due channels in index order, as the per-channel test did: a channel's next_active()
  // changes only by its own tick and by enqueue, both mirrored into channel_next_. Its
  // padding (kNever) is never due and never the minimum.
  const std::size_t n = channel_count_;
  for (std::size_t base = 0; base < n; base += 64) {
    std::uint64_t due = 0;
    if (skip_idle()) {
      const std::size_t end = std::min(padded_channels_, base + 64);
      for (std::size_t g = base; g < end; g += kGroup) {  // a group's bits with constant shifts, then placed
        std::uint64_t group = 0;
        for (std::size_t k = 0; k < kGroup; ++k) group |= std::uint64_t{channel_next_[g + k] <= now} << k;
        due |= group << (g - base);
      }
    } else {
      due = n - base >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << (n - base)) - 1;
    }
    const std::uint64_t freed_here = DramChannel::tick_due(&channels_[base], due, now, done_, &channel_next_[base]);
    freed = freed || freed_here != 0;
    std::uint64_t& refusing = refusing_[base / 64];
    std::uint64_t to_tell = freed_here & refusing;
    refusing &= ~to_tell;
    for (; to_tell != 0; to_tell &= to_tell - 1) {
      const std::size_t i = base + static_cast<std::size_t>(std::countr_zero(to_tell));
      // Only as many of its refused clients as the channel has free slots are told, lowest
      // index first; the others stay registered. A told client retries its refused request,
      // which goes to this channel, at its notice cycle, and the clients retry in index order
      // (MemorySystem: the L2s, one clock, added to the DRAM and the engine in one order). By
      // the turn of a client after the first `room`, each of those took a slot or was refused
      // (the channel full), and nothing frees a slot before the DRAM ticks, so its retry was
      // bound to be refused, which would have left it registered as it stays. A free in a
      // DRAM tick before that cycle (a faster DRAM clock) tells some of the rest: too many
      // told is only a wasted retry.
      std::uint32_t room = channels_[i].room();
      bool left = false;
      for (std::size_t w = 0; w < client_words_; ++w) {
        std::uint64_t& waiting = refused_[i * client_words_ + w];
        std::uint64_t told = 0;
        // At most one client waiting (the usual case) is told without the loop, whose cost
        // per free outweighed what the skipped retries save.
        if (room != 0 && (waiting & (waiting - 1)) == 0) {
          told = waiting;
          room -= waiting != 0;
          waiting = 0;
        } else {
          for (; waiting != 0 && room != 0; --room) {
            told |= waiting & (~waiting + 1);
            waiting &= waiting - 1;
          }
        }
        to_notify_[w] |= told;
        left = left || waiting != 0;
      }
      if (left) refusing |= std::uint64_t{1} << (i - base);
    }
  }
  Cycle next = kNever;
  for (std::size_t g = 0; g < padded_channels_; g += kGroup)
    for (std::size_t k = 0; k < kGroup; ++k) next = std::min(next, channel_next_[g + k]);
  next_ = next;
  // Completions are announced at the last column command, with their future completion
  // time (the MemoryPort contract). For one client they come in the order the per-cycle
  // delivery at completion gave, which is what a client's FIFO needs: every read completes
  // the same CL + burst + extra_latency cycles after its last column command, commands issue
  // in increasing cycles and at most one per channel per cycle, and this pass visits channels
  // in index order, so reads are announced in order of (completion cycle, channel), the
  // delivery order. Writes, WL after their command, likewise among themselves; a read and a
  // write can be announced out of completion order, which only a client that mixes them sees.
  for (const DramCompletion& d : done_) clients_[d.client]->on_complete(d.id, clock().ps(d.cycle));
  done_.clear();
  if (freed) {
    // Also the progress of the requests just announced: their last column command freed
    // their slot (DramChannel::tick), so no announcement comes without this note. None is
    // made when the data lands any more; the client makes its own then (the L2 at the fill,
    // within its MSHR count of cycles), so the watchdog, which needs a busy stretch with no
    // progress as long as its limit (1 ms), sees no difference in a run that moves.
    note_progress();
    // The clients refused by a channel that freed a slot, in index order.
    for (std::size_t w = 0; w < client_words_; ++w)
      for (std::uint64_t m = std::exchange(to_notify_[w], 0); m != 0; m &= m - 1)
        clients_[w * 64 + static_cast<std::size_t>(std::countr_zero(m))]->on_space(clock().ps(now));
  }
}

bool Dram::busy() const {
  return std::any_of(channels_.begin(), channels_.end(), [](const DramChannel& ch) { return ch.busy(); });
}

void Dram::dump(std::ostream& os) const {
  for (std::size_t i = 0; i < channels_.size(); ++i)
    os << "ch" << i << ": held " << channels_[i].held() << ", next "
       << (channels_[i].next_active() == kNever ? std::string("never") : std::to_string(channels_[i].next_active()))
       << (i + 1 < channels_.size() ? "; " : "");
}

void Dram::finalize(Ps end) {
  const double seconds = static_cast<double>(end) * 1e-12;
  const double cycles = static_cast<double>(end) / static_cast<double>(clock().period_ps());
  std::uint64_t bytes_total = 0, busy_total = 0;
  Histogram all;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const std::string p = prefix_ + ".ch" + std::to_string(i) + ".";
    const auto bytes = stats_.value(p + "bytes");
    const auto busy = stats_.value(p + "bus_busy_cycles");
    Histogram& lat = stats_.histogram(p + "latency");
    bytes_total += bytes;
    busy_total += busy;
    all.merge(lat);
    stats_.gauge(p + "bandwidth_gbps", "bytes / simulated seconds / 1e9") = seconds > 0 ? static_cast<double>(bytes) / seconds / 1e9 : 0;
    stats_.gauge(p + "bus_utilization", "data-bus busy cycles / elapsed DRAM cycles") = cycles > 0 ? static_cast<double>(busy) / cycles : 0;
    stats_.gauge(p + "latency_mean_cycles", "mean DRAM cycles from arrival to data") = lat.mean();
    stats_.gauge(p + "latency_p99_cycles", "99th percentile of the same") = static_cast<double>(lat.quantile(0.99));
  }
  const std::string t = prefix_ + ".total.";
  stats_.gauge(t + "bandwidth_gbps", "all channels") = seconds > 0 ? static_cast<double>(bytes_total) / seconds / 1e9 : 0;
  stats_.gauge(t + "bus_utilization", "mean over channels") =
      cycles > 0 ? static_cast<double>(busy_total) / cycles / static_cast<double>(channels_.size()) : 0;
  stats_.gauge(t + "latency_mean_cycles", "all channels") = all.mean();
  stats_.gauge(t + "latency_p99_cycles", "all channels") = static_cast<double>(all.quantile(0.99));
  stats_.gauge(t + "peak_bytes_per_cycle_per_channel", "atom bytes / max(tCCD, burst cycles)") = config_.peak_bytes_per_cycle();
}

}  // namespace lvbrt::sim
