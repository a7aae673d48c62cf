// `lvbrt sim-mem TRACE | --synthetic KIND [--config FILE] [--json]`: replays a memory trace
// through the simulated memory system (L1 + RAB per unit, L2 per unit type, GDDR3) and
// reports cache and DRAM statistics. Trace formats: docs/sim.md.

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "build_info.h"
#include "cli_common.h"
#include "cli_outputs.h"
#include "commands.h"
#include "lvbrt/base/error.h"
#include "lvbrt/base/host_memory.h"
#include "lvbrt/sim/core/sim_error.h"
#include "lvbrt/sim/memsys/memory_config.h"
#include "lvbrt/sim/memsys/trace.h"
#include "lvbrt/sim/memsys/trace_replay.h"
#include "progress.h"

namespace lvbrt::cli {
namespace {

struct SimMemArgs {
  std::string trace, config, synthetic, save;
  sim::SyntheticOptions synth;
  std::uint32_t outstanding = 0;
  bool json = false, no_skip = false;
};

std::string fmt(const char* format, auto... values) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, values...);
  return buf;
}

// To `out`: stdout, or stderr when --save - puts the trace there.
void print_text(const sim::MemoryConfig& cfg, const std::string& source, const sim::ReplayRun& run, std::FILE* out) {
  std::ostringstream os;
  const nlohmann::json& s = run.stats;
  const sim::ReplayResult& r = run.result;
  os << "trace        " << source << "  (" << r.requests << " requests)\n"
     << "simulated    " << r.core_cycles << " core cycles at " << cfg.core_mhz << " MHz = "
     << fmt("%.3f us", static_cast<double>(r.end_ps) * 1e-6) << "; DRAM " << cfg.dram.channels << " ch at "
     << cfg.dram_mhz << " MHz, " << cfg.dram.scheduler << "\n"
     << "host         " << fmt("%.3f s, %.2f M requests/s", r.host_seconds, static_cast<double>(r.requests) / r.host_seconds / 1e6)
     << "\n"
     << "latency      " << fmt("mean %.1f, p99 %llu core cycles", s["requests"]["latency"]["mean"].get<double>(),
                               static_cast<unsigned long long>(s["requests"]["latency"]["p99"].get<std::uint64_t>()))
     << "\n\ncache      accesses      hit%      merged      misses      stalls\n";
  for (const char* level : {"l1", "l2"})
    for (const auto& u : cfg.units) {
      const nlohmann::json& c = s[level][u.name];
      os << fmt("%-2s %-5s %11llu %8.2f%% %11llu %11llu %11llu\n", level, u.name.c_str(),
                static_cast<unsigned long long>(c["accesses"].get<std::uint64_t>()), 100.0 * c["hit_rate"].get<double>(),
                static_cast<unsigned long long>(c["merged_misses"].get<std::uint64_t>()),
                static_cast<unsigned long long>(c["misses"].get<std::uint64_t>()),
                static_cast<unsigned long long>(c["stalls"].get<std::uint64_t>()));
    }
  os << "\ndram   reads   row hit  row miss  conflict       ACT       PRE     GB/s  bus%   lat mean  p99 (DRAM cycles)\n";
  for (std::uint32_t ch = 0; ch < cfg.dram.channels; ++ch) {
    const nlohmann::json& d = s["dram"]["ch" + std::to_string(ch)];
    auto u = [&](const char* k) { return static_cast<unsigned long long>(d[k].get<std::uint64_t>()); };
    os << fmt("ch%-2u %8llu %9llu %9llu %9llu %9llu %9llu %8.2f %5.1f %10.1f %4.0f\n", ch, u("reads"), u("row_hits"),
              u("row_misses"), u("row_conflicts"), u("activates"), u("precharges"), d["bandwidth_gbps"].get<double>(),
              100.0 * d["bus_utilization"].get<double>(), d["latency_mean_cycles"].get<double>(),
              d["latency_p99_cycles"].get<double>());
  }
  const nlohmann::json& t = s["dram"]["total"];
  os << fmt("total %.2f GB/s, bus %.1f%%, latency mean %.1f p99 %.0f DRAM cycles\n", t["bandwidth_gbps"].get<double>(),
            100.0 * t["bus_utilization"].get<double>(), t["latency_mean_cycles"].get<double>(),
            t["latency_p99_cycles"].get<double>());
  if (out == stdout)
    write_stdout(os.str());
  else
    std::fputs(os.str().c_str(), out);
}

// A configuration larger than the machine would be killed for memory while it is built (the
// tag arrays and buffers are written when allocated): refuse it first, naming the file.
void check_fits_host(const sim::MemoryConfig& cfg, const std::string& source) {
  const auto host = physical_memory_bytes();
  const std::uint64_t need = cfg.host_bytes();
  if (!host || need <= *host) return;
  throw InputError(FileLoc{source, 0}, "the memory system needs about " + memory_text(need) +
                                           " of host memory (caches, RABs, MSHRs), more than this machine's " +
                                           memory_text(*host) + "; reduce the unit counts, cache sizes or rab rows x rays_per_row");
}

void run(const SimMemArgs& a) {
  if (a.trace.empty() == a.synthetic.empty()) throw UsageError("sim-mem: give either TRACE or --synthetic KIND");
  Outputs outputs;
  OutputFile* save = a.save.empty() ? nullptr : &outputs.add("--save", a.save);
  if (a.json && save && save->is_stdout()) throw UsageError("--save -: standard output carries --json's report; name a file");
  sim::MemoryConfig cfg = a.config.empty() ? sim::MemoryConfig{} : sim::load_memory_config(a.config);
  check_fits_host(cfg, a.config);
  if (a.no_skip) cfg.skip_idle = false;
  std::vector<sim::TraceEntry> trace;
  std::string source;
  if (!a.synthetic.empty()) {
    sim::SyntheticOptions o = a.synth;
    o.kind = a.synthetic;
    if (o.requesters > cfg.total_units())
      throw UsageError("--requesters: " + std::to_string(o.requesters) + " exceeds the " + std::to_string(cfg.total_units()) + " units");
    try {
      trace = sim::make_synthetic(o);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    source = "synthetic " + o.kind;
  } else {
    trace = sim::read_trace(a.trace, cfg.total_units());
    source = a.trace;
  }
  if (save) {
    if (a.save.ends_with(".bin"))
      sim::write_trace_binary(save->stream(), trace);
    else
      sim::write_trace_text(save->stream(), trace);
  }
  if (trace.empty()) throw InputError(FileLoc{source, 0}, "trace has no entries");
  sim::ReplayOptions options;
  options.max_outstanding = a.outstanding;
  sim::ReplayRun result;
  {
    // run_replay takes a plain function pointer: the one Progress of this run is reached
    // through a static.
    static Progress* current = nullptr;
    Progress progress("sim-mem");
    current = &progress;
    const auto update = [](std::uint64_t answered, std::uint64_t total) { current->update(answered, total); };
    try {
      result = sim::run_replay(cfg, trace, options, trace.size() >= (1u << 21) ? +update : nullptr);
    } catch (const sim::SimulationError& e) {
      progress.finish();  // keep the one-line contract on stderr's first line; the dump follows
      throw std::runtime_error(std::string("simulation aborted: ") + e.what());
    }
    current = nullptr;
  }
  outputs.commit_all();  // the saved trace, once the run succeeded
  if (a.json) {
    nlohmann::json j = json_document("lvbrt.sim-mem", 1);
    j.update({{"trace", source},
                        {"config", sim::to_json(cfg)},
                        {"result",
                         {{"requests", result.result.requests},
                          {"core_cycles", result.result.core_cycles},
                          {"end_ps", result.result.end_ps},
                          {"host_seconds", result.result.host_seconds},
                          {"engine_steps", result.result.engine_steps},
                          {"engine_ticks", result.result.engine_ticks}}},
                        {"stats", result.stats}});
    write_stdout(j.dump(2) + '\n');
  } else {
    print_text(cfg, source, result, outputs.report());
  }
}

}  // namespace

void register_sim_mem(CLI::App& app) {
  auto a = std::make_shared<SimMemArgs>();
  CLI::App* cmd = app.add_subcommand("sim-mem", "Replay a memory trace through the simulated memory system (caches, RAB, GDDR3)");
  cmd->add_option("trace", a->trace, "Trace file (text or binary; see docs/sim.md)");
  cmd->add_option("--config", a->config, "Memory configuration (TOML; defaults: Table 2 caches and the GDDR3 preset)");
  cmd->add_option("--synthetic", a->synthetic, "Generate the trace instead: stream, random or strided");
  cmd->add_option("--count", a->synth.count, "Synthetic: number of requests")->capture_default_str();
  cmd->add_option("--seed", a->synth.seed, "Synthetic random: seed")->capture_default_str();
  cmd->add_option("--stride", a->synth.stride, "Synthetic strided: bytes between a requester's accesses")->capture_default_str();
  cmd->add_option("--requesters", a->synth.requesters, "Synthetic: units 0..N-1 issue round-robin")->capture_default_str();
  cmd->add_option("--bytes", a->synth.access_bytes, "Synthetic: bytes per access")->capture_default_str();
  cmd->add_option("--footprint", a->synth.footprint, "Synthetic: bytes of address space")->capture_default_str();
  cmd->add_option("--interval", a->synth.interval, "Synthetic: cycles between a requester's requests (0 = as fast as accepted)")
      ->capture_default_str();
  cmd->add_option("--outstanding", a->outstanding, "Max outstanding misses per requester (0 = RAB-bound, 1 = blocking)")
      ->capture_default_str();
  cmd->add_option("--save", a->save, "Also write the trace to FILE (binary when it ends in .bin; - for text on stdout)");
  cmd->add_flag("--no-skip", a->no_skip, "Tick every cycle instead of skipping idle stretches (reference mode)");
  cmd->add_flag("--json", a->json, "Print JSON on stdout instead of text");
  cmd->callback([a] { run(*a); });
}

}  // namespace lvbrt::cli
