#pragma once
// Statistics registered by name (style-examples.md §5.7): components ask the registry for a
// counter once, keep the reference and increment it directly, so counting costs nothing
// extra. Names are dotted paths ("l1.trv.hits"); the JSON output nests them.

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace lvbrt::sim {

/// Latency distribution: exact per-value bins up to a limit, one overflow bin above it
/// (its largest sample is kept), so mean is exact and quantiles are exact below the limit.
class Histogram {
 public:
  explicit Histogram(std::uint64_t exact_limit = 4096) : bins_(exact_limit + 1, 0) {}

  void add(std::uint64_t v) { add(v, 1); }
  /// n samples of the value v at once (a run of answers with one latency).
  void add(std::uint64_t v, std::uint64_t n) {
    count_ += n;
    sum_ += v * n;
    if (v > max_) max_ = v;
    bins_[v < bins_.size() - 1 ? v : bins_.size() - 1] += n;
  }
  std::uint64_t count() const { return count_; }
  std::uint64_t max() const { return max_; }
  double mean() const { return count_ ? static_cast<double>(sum_) / static_cast<double>(count_) : 0.0; }
  /// Smallest v with at least q * count samples <= v (0 when empty).
  std::uint64_t quantile(double q) const;
  /// Adds another histogram's samples (same limit).
  void merge(const Histogram& other);

 private:
  std::vector<std::uint64_t> bins_;
  std::uint64_t count_ = 0, sum_ = 0, max_ = 0;
};

/// Named counters, gauges and histograms with stable addresses.
class StatsRegistry {
 public:
  /// The counter called `name`, created at 0; the same reference for the same name, so
  /// several components can share one counter (all L1s of one unit type).
  std::uint64_t& counter(const std::string& name, const std::string& description = {});
  /// A floating-point value computed at the end of a run (bandwidth, utilization).
  double& gauge(const std::string& name, const std::string& description = {});
  Histogram& histogram(const std::string& name, const std::string& description = {});

  /// Value of a counter; throws std::out_of_range for an unknown name.
  std::uint64_t value(const std::string& name) const;
  double gauge_value(const std::string& name) const;
  bool has(const std::string& name) const;
  std::vector<std::string> names() const;

  /// Nested JSON: dotted names become objects; histograms become {count, mean, p50, p99, max}.
  nlohmann::json to_json() const;
  /// Names and descriptions, for documentation.
  nlohmann::json describe() const;

 private:
  enum class Kind { kCounter, kGauge, kHistogram };
  struct Entry {
    std::string name, description;
    Kind kind;
    std::size_t index;
  };
  const Entry* find(const std::string& name) const;
  Entry& add(const std::string& name, const std::string& description, Kind kind);

  std::vector<Entry> entries_;
  std::deque<std::uint64_t> counters_;
  std::deque<double> gauges_;
  std::deque<Histogram> histograms_;
};

}  // namespace lvbrt::sim
