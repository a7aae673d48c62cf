#include "lvbrt/sim/core/stats.h"

#include <algorithm>
#include <stdexcept>

namespace lvbrt::sim {

std::uint64_t Histogram::quantile(double q) const {
  if (count_ == 0) return 0;
  const auto want = static_cast<std::uint64_t>(q * static_cast<double>(count_) + 0.999999);
  std::uint64_t seen = 0;
  for (std::size_t v = 0; v + 1 < bins_.size(); ++v) {
    seen += bins_[v];
    if (seen >= want) return v;
  }
  return max_;  // in the overflow bin: the best bound we have
}

void Histogram::merge(const Histogram& other) {
  for (std::size_t i = 0; i < bins_.size() && i < other.bins_.size(); ++i) bins_[i] += other.bins_[i];
  count_ += other.count_;
  sum_ += other.sum_;
  max_ = std::max(max_, other.max_);
}

const StatsRegistry::Entry* StatsRegistry::find(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.name == name) return &e;
  return nullptr;
}

StatsRegistry::Entry& StatsRegistry::add(const std::string& name, const std::string& description, Kind kind) {
  for (Entry& e : entries_)
    if (e.name == name) {
      if (e.kind != kind) throw std::logic_error("statistic '" + name + "' registered with two kinds");
      return e;
    }
  std::size_t index = 0;
  switch (kind) {
    case Kind::kCounter: index = counters_.size(), counters_.push_back(0); break;
    case Kind::kGauge: index = gauges_.size(), gauges_.push_back(0.0); break;
    case Kind::kHistogram: index = histograms_.size(), histograms_.emplace_back(); break;
  }
  entries_.push_back({name, description, kind, index});
  return entries_.back();
}

std::uint64_t& StatsRegistry::counter(const std::string& name, const std::string& description) {
  return counters_[add(name, description, Kind::kCounter).index];
}
double& StatsRegistry::gauge(const std::string& name, const std::string& description) {
  return gauges_[add(name, description, Kind::kGauge).index];
}
Histogram& StatsRegistry::histogram(const std::string& name, const std::string& description) {
  return histograms_[add(name, description, Kind::kHistogram).index];
}

bool StatsRegistry::has(const std::string& name) const { return find(name) != nullptr; }

std::uint64_t StatsRegistry::value(const std::string& name) const {
  const Entry* e = find(name);
  if (!e || e->kind != Kind::kCounter) throw std::out_of_range("no counter '" + name + "'");
  return counters_[e->index];
}
double StatsRegistry::gauge_value(const std::string& name) const {
  const Entry* e = find(name);
  if (!e || e->kind != Kind::kGauge) throw std::out_of_range("no gauge '" + name + "'");
  return gauges_[e->index];
}

std::vector<std::string> StatsRegistry::names() const {
  std::vector<std::string> out;
  for (const Entry& e : entries_) out.push_back(e.name);
  return out;
}

namespace {
nlohmann::json& slot_for(nlohmann::json& root, const std::string& dotted) {
  nlohmann::json* node = &root;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = dotted.find('.', start);
    nlohmann::json& child = (*node)[dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start)];
    if (dot == std::string::npos) return child;
    node = &child;
    start = dot + 1;
  }
}
}  // namespace

nlohmann::json StatsRegistry::to_json() const {
  nlohmann::json root = nlohmann::json::object();
  for (const Entry& e : entries_) {
    nlohmann::json& slot = slot_for(root, e.name);
    switch (e.kind) {
      case Kind::kCounter: slot = counters_[e.index]; break;
      case Kind::kGauge: slot = gauges_[e.index]; break;
      case Kind::kHistogram: {
        const Histogram& h = histograms_[e.index];
        slot = {{"count", h.count()}, {"mean", h.mean()}, {"p50", h.quantile(0.5)}, {"p99", h.quantile(0.99)}, {"max", h.max()}};
        break;
      }
    }
  }
  return root;
}

nlohmann::json StatsRegistry::describe() const {
  nlohmann::json out = nlohmann::json::object();
  for (const Entry& e : entries_) out[e.name] = e.description;
  return out;
}

}  // namespace lvbrt::sim
