#include "server/metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace smd::server {
namespace {

// Numbers as Prometheus parses them: integers without a fraction, +Inf/-Inf/NaN spelled out.
std::string FormatValue(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  if (v == std::floor(v) && std::fabs(v) < 1e15) return absl::StrFormat("%.0f", v);
  // The shortest of %.15g/%.17g that reads back exactly: 0.005, not 0.0050000000000000001.
  const std::string short_form = absl::StrFormat("%.15g", v);
  return std::stod(short_form) == v ? short_form : absl::StrFormat("%.17g", v);
}

bool ValidName(const std::string& name) {
  if (name.empty()) return false;
  for (size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const bool letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':';
    if (!letter && !(i > 0 && c >= '0' && c <= '9')) return false;
  }
  return true;
}

// HELP text escapes backslash and newline only.
std::string EscapeHelp(const std::string& help) {
  std::string out;
  for (char c : help) {
    if (c == '\\') out += "\\\\";
    else if (c == '\n') out += "\\n";
    else out += c;
  }
  return out;
}

}  // namespace

std::string EscapeLabelValue(const std::string& value) {
  std::string out;
  for (char c : value) {
    if (c == '\\') out += "\\\\";
    else if (c == '"') out += "\\\"";
    else if (c == '\n') out += "\\n";
    else out += c;
  }
  return out;
}

void Counter::Increment(double amount) {
  if (!(amount >= 0)) return;  // a counter never goes down (and NaN is dropped)
  std::lock_guard<std::mutex> lock(mu_);
  value_ += amount;
}

double Counter::value() const {
  std::lock_guard<std::mutex> lock(mu_);
  return value_;
}

void Gauge::Set(double value) {
  std::lock_guard<std::mutex> lock(mu_);
  value_ = value;
}

double Gauge::value() const {
  std::lock_guard<std::mutex> lock(mu_);
  return value_;
}

Histogram::Histogram(std::vector<double> upper_bounds)
    : bounds_(std::move(upper_bounds)), counts_(bounds_.size() + 1, 0) {
  if (!std::is_sorted(bounds_.begin(), bounds_.end())) {
    throw std::invalid_argument("histogram bounds must be ascending");
  }
}

void Histogram::Observe(double value) {
  // Bucket i counts values <= bounds_[i] (the "le" semantics), the last one the rest.
  const size_t i = std::lower_bound(bounds_.begin(), bounds_.end(), value) - bounds_.begin();
  std::lock_guard<std::mutex> lock(mu_);
  ++counts_[i];
  sum_ += value;
}

Histogram::Snapshot Histogram::snapshot() const {
  Snapshot s;
  s.upper_bounds = bounds_;
  std::lock_guard<std::mutex> lock(mu_);
  uint64_t running = 0;
  for (uint64_t c : counts_) {
    running += c;
    s.cumulative.push_back(running);
  }
  s.count = running;
  s.sum = sum_;
  return s;
}

Counter& CounterFamily::WithLabel(const std::string& value) {
  std::lock_guard<std::mutex> lock(mu_);
  std::unique_ptr<Counter>& c = counters_[value];
  if (c == nullptr) c = std::make_unique<Counter>();
  return *c;
}

std::map<std::string, double> CounterFamily::values() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::map<std::string, double> out;
  for (const auto& [label, counter] : counters_) out[label] = counter->value();
  return out;
}

MetricsRegistry::Entry& MetricsRegistry::Add(const std::string& name, const std::string& help,
                                             const std::string& type) {
  if (!ValidName(name)) throw std::invalid_argument("invalid metric name: " + name);
  for (const Entry& e : entries_) {
    if (e.name == name) throw std::invalid_argument("metric added twice: " + name);
  }
  entries_.push_back(Entry{name, help, type});
  return entries_.back();
}

Counter& MetricsRegistry::AddCounter(const std::string& name, const std::string& help) {
  std::lock_guard<std::mutex> lock(mu_);
  Entry& e = Add(name, help, "counter");
  counters_.push_back(std::make_unique<Counter>());
  e.counter = counters_.back().get();
  return *e.counter;
}

CounterFamily& MetricsRegistry::AddCounterFamily(const std::string& name, const std::string& help,
                                                 const std::string& label) {
  std::lock_guard<std::mutex> lock(mu_);
  Entry& e = Add(name, help, "counter");
  families_.push_back(std::make_unique<CounterFamily>(label));
  e.family = families_.back().get();
  return *e.family;
}

Gauge& MetricsRegistry::AddGauge(const std::string& name, const std::string& help) {
  std::lock_guard<std::mutex> lock(mu_);
  Entry& e = Add(name, help, "gauge");
  gauges_.push_back(std::make_unique<Gauge>());
  e.gauge = gauges_.back().get();
  return *e.gauge;
}

Histogram& MetricsRegistry::AddHistogram(const std::string& name, const std::string& help,
                                         std::vector<double> upper_bounds) {
  std::lock_guard<std::mutex> lock(mu_);
  Entry& e = Add(name, help, "histogram");
  histograms_.push_back(std::make_unique<Histogram>(std::move(upper_bounds)));
  e.histogram = histograms_.back().get();
  return *e.histogram;
}

void MetricsRegistry::AddInfo(const std::string& name, const std::string& help,
                              std::vector<std::pair<std::string, std::string>> labels) {
  std::lock_guard<std::mutex> lock(mu_);
  Add(name, help, "gauge").info = std::move(labels);
}

std::string MetricsRegistry::Render() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::string out;
  for (const Entry& e : entries_) {
    absl::StrAppend(&out, "# HELP ", e.name, " ", EscapeHelp(e.help), "\n# TYPE ", e.name, " ",
                    e.type, "\n");
    if (e.counter != nullptr) {
      absl::StrAppend(&out, e.name, " ", FormatValue(e.counter->value()), "\n");
    } else if (e.family != nullptr) {
      for (const auto& [label, value] : e.family->values()) {
        absl::StrAppend(&out, e.name, "{", e.family->label(), "=\"", EscapeLabelValue(label), "\"} ",
                        FormatValue(value), "\n");
      }
    } else if (e.gauge != nullptr) {
      absl::StrAppend(&out, e.name, " ", FormatValue(e.gauge->value()), "\n");
    } else if (e.histogram != nullptr) {
      const Histogram::Snapshot s = e.histogram->snapshot();
      for (size_t i = 0; i < s.upper_bounds.size(); ++i) {
        absl::StrAppend(&out, e.name, "_bucket{le=\"", FormatValue(s.upper_bounds[i]), "\"} ",
                        s.cumulative[i], "\n");
      }
      absl::StrAppend(&out, e.name, "_bucket{le=\"+Inf\"} ", s.count, "\n", e.name, "_sum ",
                      FormatValue(s.sum), "\n", e.name, "_count ", s.count, "\n");
    } else {
      std::string labels;
      for (const auto& [key, value] : e.info) {
        absl::StrAppend(&labels, labels.empty() ? "" : ",", key, "=\"", EscapeLabelValue(value), "\"");
      }
      absl::StrAppend(&out, e.name, "{", labels, "} 1\n");
    }
  }
  return out;
}

}  // namespace smd::server
