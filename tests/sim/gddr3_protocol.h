#pragma once
// An independent GDDR3 protocol checker: it replays one channel's command log and checks
// every command against the timing table of tni-simulator.md §1.4, with the constraints
// written down here from that table and its text (GPGPU-Sim's semantics), never from the
// simulator's DerivedTiming. For each command it also names the constraints that bound it
// exactly (zero slack), so tests can show that each constraint is reached, not only obeyed.

#include <algorithm>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "lvbrt/sim/dram/dram_channel.h"
#include "lvbrt/sim/dram/dram_config.h"

namespace lvbrt::sim::testing {

/// The timing table's own values, in DRAM command cycles. The defaults are tni-simulator.md
/// §1.4's Samsung K4J52324QH-HC12 column, typed in from the document.
struct Gddr3Table {
  std::uint64_t nbk = 8, tCCD = 2, tRRD = 8, tRCD = 12, tRAS = 25, tRP = 10, tRC = 35, CL = 10, WL = 7, tCDLR = 6,
                tWR = 11;
  std::uint64_t burst_length = 4, data_command_ratio = 2;
  std::uint64_t tFAW = 0;             ///< 0: no four-activate window
  std::uint64_t tREFI = 0, tRFC = 0;  ///< used when refresh is on
  bool refresh = false;
  std::uint64_t extra_latency = 0;    ///< added to every completion (not GDDR3's)

  /// The table values of a configuration (what a user writes in [dram.timing]), nothing derived.
  static Gddr3Table of(const DramConfig& c) {
    const DramTiming& t = c.timing;
    return {t.nbk, t.tCCD, t.tRRD, t.tRCD, t.tRAS, t.tRP, t.tRC, t.CL, t.WL, t.tCDLR, t.tWR, c.burst_length,
            c.data_command_ratio, t.tFAW, t.tREFI, t.tRFC, c.refresh, c.extra_latency};
  }
  // The spacings GDDR3 implies beyond the table (tni-simulator.md §1.4, "Derived at init"),
  // written from the document: a burst of BL beats on a DDR bus takes BL/2 command cycles.
  std::uint64_t burst() const { return burst_length / data_command_ratio; }
  std::uint64_t read_to_write() const { return CL + burst_length / 2 + 2 - WL; }      // tRTW
  std::uint64_t write_to_read() const { return WL + burst_length / 2 + tCDLR; }       // tWTR
  std::uint64_t write_to_precharge() const { return WL + burst_length / 2 + tWR; }    // tWTP
  std::uint64_t activate_to_write() const { return tRCD > WL + 1 ? tRCD - (WL + 1) : 0; }  // tRCDWR
  std::uint64_t read_to_precharge() const { return burst_length / 2; }                // tRTP
};

/// What the checker knows of a request: where it goes and what it moves.
struct CheckedRequest {
  std::uint32_t bank = 0, row = 0;
  bool write = false;
  std::uint32_t atoms = 1;         ///< column commands it needs
  std::uint64_t visible = 0;       ///< first cycle the channel may act on it
  std::optional<std::uint64_t> completed;  ///< the cycle its data landed, if known
};

struct ProtocolReport {
  std::vector<std::string> violations;
  /// Per log entry, the constraints whose bound equals the command's cycle.
  std::vector<std::set<std::string>> binding;
  /// How many commands each constraint bound exactly.
  std::map<std::string, std::uint64_t> binding_count;
  bool ok() const { return violations.empty(); }
  std::string summary(std::size_t max_lines = 8) const {
    std::ostringstream os;
    for (std::size_t i = 0; i < violations.size() && i < max_lines; ++i) os << violations[i] << "\n";
    if (violations.size() > max_lines) os << "... " << violations.size() - max_lines << " more\n";
    return os.str();
  }
};

/// Replays `log` (one channel, in issue order) against `table`. `requests` maps request ids to
/// what they are; a column command of an unknown id is a violation.
inline ProtocolReport check_gddr3_log(const Gddr3Table& table, const std::vector<CommandRecord>& log,
                                      const std::map<std::uint64_t, CheckedRequest>& requests) {
  ProtocolReport report;
  report.binding.resize(log.size());
  constexpr std::uint64_t kNone = ~std::uint64_t{0};
  struct BankState {
    std::uint64_t open_row = kNone;
    std::uint64_t act = kNone, pre = kNone, rd = kNone, wr = kNone;  // last commands, this bank
  };
  std::vector<BankState> banks(table.nbk);
  std::uint64_t last_command = kNone, last_rd = kNone, last_wr = kNone, last_column = kNone, last_ref = kNone;
  std::vector<std::uint64_t> acts;  // every ACT, for tRRD and tFAW
  std::vector<std::pair<std::uint64_t, std::uint64_t>> data_windows;  // [first, end) of each burst
  std::uint64_t refreshes = 0;
  std::map<std::uint64_t, std::uint32_t> columns_of;
  std::map<std::uint64_t, std::uint64_t> last_column_of;

  for (std::size_t i = 0; i < log.size(); ++i) {
    const CommandRecord& c = log[i];
    const std::uint64_t now = c.cycle;
    std::ostringstream where;
    where << "cycle " << now << ": " << command_name(c.command) << " bank " << c.bank << " row " << c.row
          << " (request " << c.id << ")";
    // Each constraint: a lower bound on this command's cycle, by name.
    std::vector<std::pair<std::string, std::uint64_t>> bounds;
    const auto after = [&](const char* name, std::uint64_t then, std::uint64_t gap) {
      if (then != kNone) bounds.emplace_back(name, then + gap);
    };
    const auto fail = [&](const std::string& what) { report.violations.push_back(where.str() + ": " + what); };

    after("command bus", last_command, 1);
    if (c.bank >= table.nbk) {
      fail("no such bank");
      continue;
    }
    BankState& b = banks[c.bank];
    // Once a refresh is due the controller only closes banks until it has refreshed
    // (docs/sim.md, DRAM): any other command then postpones the refresh.
    const bool refresh_due = table.refresh && now >= (refreshes + 1) * table.tREFI;
    if (refresh_due && c.command != DramCommand::kPrecharge && c.command != DramCommand::kRefresh)
      fail("refresh " + std::to_string(refreshes + 1) + " due since " + std::to_string((refreshes + 1) * table.tREFI));

    switch (c.command) {
      case DramCommand::kActivate: {
        if (b.open_row != kNone) fail("bank already open");
        after("tRC", b.act, table.tRC);
        after("tRP", b.pre, table.tRP);
        // tRRD: the most recent ACT of another bank.
        for (std::uint32_t k = 0; k < table.nbk; ++k)
          if (k != c.bank) after("tRRD", banks[k].act, table.tRRD);
        if (table.tFAW && acts.size() >= 4) after("tFAW", acts[acts.size() - 4], table.tFAW);
        after("tRFC", last_ref, table.tRFC);
        // The log names the request an ACT opens its row for.
        if (const auto r = requests.find(c.id); r != requests.end()) {
          if (r->second.bank != c.bank || r->second.row != c.row) fail("ACT for another bank or row than the request's");
          bounds.emplace_back("arrival", r->second.visible);
        }
        b.open_row = c.row;
        b.act = now;
        b.rd = b.wr = kNone;
        acts.push_back(now);
        break;
      }
      case DramCommand::kPrecharge: {
        if (b.open_row == kNone) fail("bank not open");
        if (b.open_row != kNone && b.open_row != c.row) fail("logged row is not the open row");
        after("tRAS", b.act, table.tRAS);
        after("tRTP", b.rd, table.read_to_precharge());
        after("tWR", b.wr, table.write_to_precharge());
        b.open_row = kNone;
        b.pre = now;
        break;
      }
      case DramCommand::kRead:
      case DramCommand::kWrite: {
        const bool write = c.command == DramCommand::kWrite;
        const auto r = requests.find(c.id);
        if (r == requests.end()) {
          fail("unknown request");
        } else {
          const CheckedRequest& q = r->second;
          if (q.write != write) fail(write ? "WR for a read request" : "RD for a write request");
          if (q.bank != c.bank || q.row != c.row) fail("column command for another bank or row than the request's");
          bounds.emplace_back("arrival", q.visible);
          ++columns_of[c.id];
          last_column_of[c.id] = now;
        }
        if (b.open_row != c.row) fail(b.open_row == kNone ? "bank not open" : "another row is open");
        after(write ? "tRCDWR" : "tRCD", b.act, write ? table.activate_to_write() : table.tRCD);
        after("tCCD", last_column, table.tCCD);
        if (write)
          after("tRTW", last_rd, table.read_to_write());
        else
          after("tWTR", last_wr, table.write_to_read());
        // The data bus: this burst must not overlap an earlier one (same direction: the
        // previous burst ends before this one starts).
        const std::uint64_t first = now + (write ? table.WL : table.CL), end = first + table.burst();
        // Bursts start in issue order when tRTW and tWTR hold, so the last few are enough.
        for (std::size_t k = data_windows.size() > 4 ? data_windows.size() - 4 : 0; k < data_windows.size(); ++k)
          if (first < data_windows[k].second && data_windows[k].first < end) fail("data burst overlaps an earlier one");
        if (last_column != kNone) {
          const std::uint64_t prev_end = data_windows.back().second;
          const std::uint64_t lead = write ? table.WL : table.CL;
          if (prev_end >= lead) bounds.emplace_back("data bus", prev_end - lead);
        }
        data_windows.emplace_back(first, end);
        (write ? b.wr : b.rd) = now;
        (write ? last_wr : last_rd) = now;
        last_column = now;
        break;
      }
      case DramCommand::kRefresh: {
        if (!table.refresh) fail("refresh while refresh is off");
        for (std::uint32_t k = 0; k < table.nbk; ++k) {
          if (banks[k].open_row != kNone) fail("bank " + std::to_string(k) + " open");
          after("tRP", banks[k].pre, table.tRP);
          after("tRC", banks[k].act, table.tRC);
        }
        after("tRFC", last_ref, table.tRFC);
        bounds.emplace_back("tREFI", (refreshes + 1) * table.tREFI);
        ++refreshes;
        last_ref = now;
        break;
      }
    }
    for (const auto& [name, earliest] : bounds) {
      if (now < earliest)
        fail(name + ": needs cycle " + std::to_string(earliest));
      else if (now == earliest)
        report.binding[i].insert(name);
    }
    for (const std::string& name : report.binding[i]) ++report.binding_count[name];
    last_command = now;
  }

  // Every request moved its atoms with its own kind of column command, and its data landed
  // CL (reads) or WL (writes) plus the burst after its last one.
  for (const auto& [id, q] : requests) {
    const auto n = columns_of.find(id);
    const std::uint32_t got = n == columns_of.end() ? 0 : n->second;
    if (got != q.atoms) {
      report.violations.push_back("request " + std::to_string(id) + ": " + std::to_string(got) +
                                  " column commands, needs " + std::to_string(q.atoms));
      continue;
    }
    if (!q.completed) continue;
    const std::uint64_t lands = last_column_of.at(id) + (q.write ? table.WL : table.CL) + table.burst() + table.extra_latency;
    if (*q.completed != lands)
      report.violations.push_back("request " + std::to_string(id) + ": completed at " + std::to_string(*q.completed) +
                                  ", its data lands at " + std::to_string(lands));
  }
  return report;
}

}  // namespace lvbrt::sim::testing
