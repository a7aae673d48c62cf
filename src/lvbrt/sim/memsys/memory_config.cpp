#include "lvbrt/sim/memsys/memory_config.h"

#include <algorithm>
#include <set>

#include "lvbrt/base/error.h"
#include "lvbrt/base/file_bytes.h"
#include "lvbrt/sim/core/time.h"
#include "lvbrt/sim/dram/dram_timing.h"
#include "lvbrt/sim/dram/scheduler.h"
#include "lvbrt/sim/memsys/toml_reader.h"

namespace lvbrt::sim {

std::array<UnitTypeMemory, 3> MemoryConfig::default_units() {
  auto unit = [](const char* name, std::uint32_t count, std::uint32_t l1_kb, std::uint32_t l1_ways, std::uint32_t l2_kb) {
    UnitTypeMemory u;
    u.name = name;
    u.count = count;
    u.l1.geometry = {l1_kb * 1024, l1_ways, 64, 0, 1};
    u.l2.geometry = {l2_kb * 1024, 2, 64, 10, 4};
    return u;
  };
  return {unit("trv", 24, 8, 2, 128), unit("list", 12, 4, 2, 32), unit("ist", 12, 16, 4, 128)};
}

std::uint32_t MemoryConfig::total_units() const {
  std::uint32_t n = 0;
  for (const auto& u : units) n += u.count;
  return n;
}

// The per-item sizes are the structures' own: a tag way is a tag and an LRU stamp (16 B); a
// parked requester is a 16-byte run in the RAB, a 24-byte slot in the response queue and a
// 16-byte one in the retry queue; an L2 waiter is a 4-byte L1 index. Per row or MSHR entry
// 128 B covers the entry, its hash buckets and its request, fill and return queue slots;
// 1 KiB per L1 its object (under 800 B) and the vectors' headers.
std::uint64_t MemoryConfig::host_bytes() const {
  std::uint64_t total = 0;
  for (const UnitTypeMemory& u : units) {
    const std::uint64_t l1_ways = u.l1.geometry.size_bytes / u.l1.geometry.line_bytes;
    const std::uint64_t parked = std::uint64_t{u.l1.rab_rows} * u.l1.rays_per_row;
    const std::uint64_t l1 = 1024 + 16 * l1_ways + (16 + 24 + 16) * parked + 128 * std::uint64_t{u.l1.rab_rows};
    const std::uint64_t l2_ways = u.l2.geometry.size_bytes / u.l2.geometry.line_bytes;
    const std::uint64_t l2 = 16 * l2_ways + 4 * std::uint64_t{u.l2.mshrs} * u.l2.mshr_merge + 128 * std::uint64_t{u.l2.mshrs};
    total += u.count * l1 + l2;
  }
  const std::uint64_t channel = 64 * std::uint64_t{dram.sched_queue} + 128 * std::uint64_t{dram.timing.nbk} + 1024;
  return total + dram.channels * channel;
}

std::uint64_t MemoryConfig::quiet_stretch_ps() const {
  const DerivedTiming d = derive_timing(dram.timing, dram.burst_length, dram.data_command_ratio, dram.bus_bytes_per_chip,
                                        dram.chips_per_channel);
  std::uint64_t core_cycles = 4 + 2 * std::uint64_t{hop_latency};
  std::uint64_t atoms = 1;
  for (const UnitTypeMemory& u : units) {
    core_cycles += u.l1.geometry.hit_latency + 2 * std::uint64_t{u.l2.geometry.hit_latency};
    atoms = std::max<std::uint64_t>(atoms, (u.l2.geometry.line_bytes + d.atom_bytes - 1) / d.atom_bytes);
  }
  const std::uint64_t dram_cycles = worst_request_cycles(dram.timing, d, atoms) + dram.extra_latency;
  return dram_cycles * ClockDomain::from_mhz(dram_mhz).period_ps() + core_cycles * ClockDomain::from_mhz(core_mhz).period_ps();
}

namespace {

constexpr std::uint64_t kBig = 1u << 30;

void read_geometry(TomlReader& r, CacheGeometry& g, bool with_banks) {
  std::uint32_t kb = g.size_bytes / 1024;
  r.uint("size_kb", kb, 1, 1u << 20);
  g.size_bytes = kb * 1024;
  r.uint("assoc", g.ways, 1, 64);
  r.uint("line", g.line_bytes, 4, 4096);
  r.uint("hit_latency", g.hit_latency, 0, 10000);
  if (with_banks) r.uint("banks", g.banks, 1, 64);
}

template <class Config>
void check(TomlReader& r, const Config& c, const toml::node* where) {
  if (std::string why = c.validate(); !why.empty()) {
    const auto colon = why.find(':');
    r.fail(where, why.substr(0, colon), why.substr(colon + 2));
  }
}

void read_unit(TomlReader& r, UnitTypeMemory& u, std::size_t type, const UnitKeys& unit_keys) {
  r.uint("count", u.count, 0, 4096);
  if (unit_keys) unit_keys(type, r);
  if (auto l1 = r.table("l1")) {
    read_geometry(*l1, u.l1.geometry, false);
    l1->finish();
    check(*l1, u.l1.geometry, r.node("l1"));
  }
  if (auto rab = r.table("rab")) {
    rab->uint("rows", u.l1.rab_rows, 1, 4096);
    rab->uint("rays_per_row", u.l1.rays_per_row, 1, 4096);
    rab->finish();
  }
  r.finish();
}

void read_l2(TomlReader& r, UnitTypeMemory& u) {
  read_geometry(r, u.l2.geometry, true);
  r.uint("mshrs", u.l2.mshrs, 1, 4096);
  r.uint("mshr_merge", u.l2.mshr_merge, 1, 4096);
  r.finish();
}

void read_dram(TomlReader& r, DramConfig& d) {
  r.uint("channels", d.channels, 1, 64);
  r.uint("chips_per_channel", d.chips_per_channel, 1, 64);
  r.uint("bus_bytes_per_chip", d.bus_bytes_per_chip, 1, 64);
  r.uint("burst_length", d.burst_length, 1, 64);
  r.uint("data_command_ratio", d.data_command_ratio, 1, 8);
  r.string("scheduler", d.scheduler);
  r.uint("sched_queue", d.sched_queue, 1, 4096);
  r.uint("channel_bit", d.channel_bit, 0, 39);
  r.string("map", d.map);
  r.uint("extra_latency", d.extra_latency, 0, kBig);
  r.boolean("refresh", d.refresh);
  if (auto t = r.table("timing")) {
    for (const TimingParam& p : timing_params()) t->uint(p.name, d.timing.*p.member, p.min, 1u << 20);
    t->finish();
  }
  r.finish();
}

}  // namespace

void read_memory_config(const toml::table& root, TomlReader& r, MemoryConfig& c, const UnitKeys& unit_keys) {
  const std::string& source = r.source();
  if (auto clock = r.table("clock")) {
    clock->uint("core_mhz", c.core_mhz, 1, 100000);
    clock->uint("dram_mhz", c.dram_mhz, 1, 100000);
    clock->finish();
  }
  for (std::size_t type = 0; type < c.units.size(); ++type)
    if (auto t = r.table(c.units[type].name)) read_unit(*t, c.units[type], type, unit_keys);
  if (auto l2 = r.table("l2")) {
    for (UnitTypeMemory& u : c.units)
      if (auto t = l2->table(u.name)) {
        read_l2(*t, u);
        check(*t, u.l2, l2->node(u.name));
      }
    l2->finish();
  }
  if (auto ic = r.table("interconnect")) {
    ic->uint("hop_latency", c.hop_latency, 1, 10000);
    ic->finish();
  }
  if (auto dram = r.table("dram")) {
    read_dram(*dram, c.dram);
    if (std::string why = c.dram.validate(); !why.empty()) {
      const auto colon = why.find(':');
      std::string key = why.substr(0, colon);
      const toml::node* where = root.at_path("dram." + key).node();
      if (!where) where = root.get("dram");
      throw InputError(FileLoc{source, where ? static_cast<int>(where->source().begin.line) : 0},
                       "dram." + key + ": " + why.substr(colon + 2));
    }
  }
  if (auto sim = r.table("sim")) {
    sim->boolean("skip_idle", c.skip_idle);
    sim->uint("watchdog_cycles", c.watchdog_cycles, 1, std::uint64_t{1} << 40);
    sim->finish();
  }
}

void check_memory_config(const MemoryConfig& c, const std::string& source) {
  for (const UnitTypeMemory& u : c.units)
    if (u.l1.geometry.line_bytes != u.l2.geometry.line_bytes)
      throw InputError(FileLoc{source, 0}, u.name + ".l1.line: must equal l2." + u.name + ".line (" +
                                               std::to_string(u.l2.geometry.line_bytes) + ")");
  if (c.total_units() == 0) throw InputError(FileLoc{source, 0}, "count: at least one unit is needed");
}

MemoryConfig parse_memory_config(std::string_view text, const std::string& source) {
  const toml::table root = parse_toml(text, source);
  MemoryConfig c;
  TomlReader r(root, "", source);
  read_memory_config(root, r, c, {});
  r.finish();
  check_memory_config(c, source);
  return c;
}

MemoryConfig load_memory_config(const std::filesystem::path& path) {
  return parse_memory_config(read_file_bytes(path), path.string());
}

nlohmann::json to_json(const MemoryConfig& c) {
  nlohmann::json j;
  j["clock"] = {{"core_mhz", c.core_mhz}, {"dram_mhz", c.dram_mhz}};
  for (const UnitTypeMemory& u : c.units) {
    const CacheGeometry& g = u.l1.geometry;
    j[u.name] = {{"count", u.count},
                 {"l1", {{"size_kb", g.size_bytes / 1024}, {"assoc", g.ways}, {"line", g.line_bytes}, {"hit_latency", g.hit_latency}}},
                 {"rab", {{"rows", u.l1.rab_rows}, {"rays_per_row", u.l1.rays_per_row}}}};
    const CacheGeometry& h = u.l2.geometry;
    j["l2"][u.name] = {{"size_kb", h.size_bytes / 1024}, {"assoc", h.ways},         {"line", h.line_bytes},
                       {"banks", h.banks},               {"hit_latency", h.hit_latency}, {"mshrs", u.l2.mshrs},
                       {"mshr_merge", u.l2.mshr_merge}};
  }
  j["interconnect"] = {{"hop_latency", c.hop_latency}};
  const DramConfig& d = c.dram;
  j["dram"] = {{"channels", d.channels},
               {"chips_per_channel", d.chips_per_channel},
               {"bus_bytes_per_chip", d.bus_bytes_per_chip},
               {"burst_length", d.burst_length},
               {"data_command_ratio", d.data_command_ratio},
               {"scheduler", d.scheduler},
               {"sched_queue", d.sched_queue},
               {"channel_bit", d.channel_bit},
               {"map", d.map},
               {"extra_latency", d.extra_latency},
               {"refresh", d.refresh}};
  for (const TimingParam& p : timing_params()) j["dram"]["timing"][p.name] = d.timing.*p.member;
  j["sim"] = {{"skip_idle", c.skip_idle}, {"watchdog_cycles", c.watchdog_cycles}};
  return j;
}

}  // namespace lvbrt::sim
