// The metrics smd-server exports on /metrics (docs/API.md lists them with their meaning),
// as prometheus-cpp families in one registry that MetricsEndpoint serves. The service and
// the scheduler update them as work happens; the three load gauges are set from the
// scheduler on every scrape (MetricsEndpoint's before_collect), so they are never stale.
//
//   ServerMetrics metrics({{"version", "0.1.0"}, {"model", "smd-default.smdmodel"}});
//   metrics.requests.WithLabel("OK").Increment();
//   metrics.batch_rows.Observe(3);
//   MetricsEndpoint endpoint(metrics.registry, [&] { metrics.active_requests.Set(2); });
//
// Thread-safe: every counter, gauge and histogram may be updated from any thread (the
// scheduler's loop, gRPC handler and finishing threads) while the endpoint's threads
// collect the registry.
#ifndef SMD_SERVER_SERVER_METRICS_H_
#define SMD_SERVER_SERVER_METRICS_H_

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

namespace smd::server {

// The counters of one family that differ in the value of one label, e.g. the status code
// of smd_requests_total{code="OK"}. Thread-safe (the family's own mutex).
class CounterByLabel {
 public:
  // `family` must outlive this (both live in ServerMetrics, the family in its registry).
  CounterByLabel(prometheus::Family<prometheus::Counter>& family, std::string label)
      : family_(family), label_(std::move(label)) {}

  // The counter whose label has `value`, created at 0 on first use. The reference stays
  // valid for the family's lifetime.
  prometheus::Counter& WithLabel(const std::string& value) { return family_.Add({{label_, value}}); }

 private:
  prometheus::Family<prometheus::Counter>& family_;
  const std::string label_;
};

struct ServerMetrics {
  // `info` becomes the labels of smd_build_info (version, model, k, device ...).
  // REQUIRES: label names valid for Prometheus ([a-zA-Z_][a-zA-Z0-9_]*, no "__" prefix),
  // each once; prometheus-cpp throws otherwise.
  explicit ServerMetrics(const std::vector<std::pair<std::string, std::string>>& info);
  ServerMetrics(const ServerMetrics&) = delete;
  ServerMetrics& operator=(const ServerMetrics&) = delete;

  // Owns every family below. Shared with the endpoint's Exposer, which holds it weakly;
  // the references below stay valid for this struct's lifetime.
  const std::shared_ptr<prometheus::Registry> registry;
  // Per GenerateMotion call, by final gRPC status code name ("OK", "INVALID_ARGUMENT" ...).
  CounterByLabel requests;
  prometheus::Histogram& request_duration;     // received -> status sent, every call
  prometheus::Histogram& queue_duration;       // submitted -> first denoising step
  prometheus::Histogram& time_to_first_chunk;  // received -> first MotionChunk queued for sending
  prometheus::Histogram& step_duration;        // one batched denoising step (one STAE forward)
  prometheus::Histogram& batch_rows;           // STAE rows in that forward
  prometheus::Counter& denoise_steps;          // request-steps done (a step over 5 requests counts 5)
  prometheus::Counter& generated_frames;       // frames of successfully finished motions
  prometheus::Gauge& active_requests;
  prometheus::Gauge& queued_requests;
  prometheus::Gauge& pending_denoise_steps;    // request-steps left over active and queued requests
};

}  // namespace smd::server

#endif  // SMD_SERVER_SERVER_METRICS_H_
