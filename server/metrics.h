// Prometheus metrics in the text exposition format (version 0.0.4): counters, gauges and
// histograms, optionally with one label, in a registry that renders them all for a scrape.
// prometheus-cpp is not packaged for Debian 12; the format is small enough to write here.
//
//   MetricsRegistry registry;
//   Counter& frames = registry.AddCounter("smd_generated_frames_total", "Frames generated.");
//   Histogram& rows = registry.AddHistogram("smd_batch_rows", "Rows per forward.", {1, 2, 4});
//   frames.Increment(60);
//   rows.Observe(3);
//   std::string body = registry.Render();  // what GET /metrics returns
//
// Every method is thread-safe; updates are cheap (a mutex per metric, never the registry's).
#ifndef SMD_SERVER_METRICS_H_
#define SMD_SERVER_METRICS_H_

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace smd::server {

class Counter {
 public:
  void Increment(double amount = 1);  // amount >= 0
  double value() const;

 private:
  mutable std::mutex mu_;
  double value_ = 0;
};

class Gauge {
 public:
  void Set(double value);
  double value() const;

 private:
  mutable std::mutex mu_;
  double value_ = 0;
};

class Histogram {
 public:
  explicit Histogram(std::vector<double> upper_bounds);  // ascending; +Inf is implicit
  void Observe(double value);

  struct Snapshot {
    std::vector<double> upper_bounds;
    std::vector<uint64_t> cumulative;  // per bound, then +Inf (= count)
    double sum = 0;
    uint64_t count = 0;
  };
  Snapshot snapshot() const;

 private:
  const std::vector<double> bounds_;
  mutable std::mutex mu_;
  std::vector<uint64_t> counts_;  // per bucket (not cumulative), last is +Inf
  double sum_ = 0;
};

// Counters that share a name and differ in the value of one label, e.g. the status code
// of smd_requests_total{code="OK"}.
class CounterFamily {
 public:
  explicit CounterFamily(std::string label) : label_(std::move(label)) {}
  Counter& WithLabel(const std::string& value);  // created at 0 on first use
  const std::string& label() const { return label_; }
  std::map<std::string, double> values() const;

 private:
  const std::string label_;
  mutable std::mutex mu_;
  std::map<std::string, std::unique_ptr<Counter>> counters_;
};

class MetricsRegistry {
 public:
  // Names must match [a-zA-Z_:][a-zA-Z0-9_:]*; each is added once. The references stay
  // valid for the registry's lifetime.
  Counter& AddCounter(const std::string& name, const std::string& help);
  CounterFamily& AddCounterFamily(const std::string& name, const std::string& help,
                                  const std::string& label);
  Gauge& AddGauge(const std::string& name, const std::string& help);
  Histogram& AddHistogram(const std::string& name, const std::string& help,
                          std::vector<double> upper_bounds);
  // A constant gauge of 1 whose labels carry facts (the build_info idiom).
  void AddInfo(const std::string& name, const std::string& help,
               std::vector<std::pair<std::string, std::string>> labels);

  std::string Render() const;

 private:
  struct Entry {
    std::string name, help, type;
    Counter* counter = nullptr;
    CounterFamily* family = nullptr;
    Gauge* gauge = nullptr;
    Histogram* histogram = nullptr;
    std::vector<std::pair<std::string, std::string>> info;
  };
  Entry& Add(const std::string& name, const std::string& help, const std::string& type);

  mutable std::mutex mu_;
  std::vector<Entry> entries_;
  std::vector<std::unique_ptr<Counter>> counters_;
  std::vector<std::unique_ptr<CounterFamily>> families_;
  std::vector<std::unique_ptr<Gauge>> gauges_;
  std::vector<std::unique_ptr<Histogram>> histograms_;
};

// Escapes a label value for the text format (backslash, double quote, newline).
std::string EscapeLabelValue(const std::string& value);

}  // namespace smd::server

#endif  // SMD_SERVER_METRICS_H_
