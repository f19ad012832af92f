// The metrics smd-server exports on /metrics (docs/API.md lists them with their meaning).
// The service and the scheduler update them as work happens; the three gauges describe
// the load and are read from the scheduler at scrape time, so they are never stale.
#ifndef SMD_SERVER_SERVER_METRICS_H_
#define SMD_SERVER_SERVER_METRICS_H_

#include <string>
#include <utility>
#include <vector>

#include "server/metrics.h"

namespace smd::server {

struct ServerMetrics {
  // `info` becomes the labels of smd_build_info (version, model, k, device ...).
  explicit ServerMetrics(std::vector<std::pair<std::string, std::string>> info);

  MetricsRegistry registry;
  // Per GenerateMotion call, by final gRPC status code name ("OK", "INVALID_ARGUMENT" ...).
  CounterFamily& requests;
  Histogram& request_duration;     // received -> status sent, every call
  Histogram& queue_duration;       // submitted -> first denoising step
  Histogram& time_to_first_chunk;  // received -> first MotionChunk queued for sending
  Histogram& step_duration;        // one batched denoising step (one STAE forward)
  Histogram& batch_rows;           // STAE rows in that forward
  Counter& denoise_steps;          // request-steps done (a step over 5 requests counts 5)
  Counter& generated_frames;       // frames of successfully finished motions
  Gauge& active_requests;
  Gauge& queued_requests;
  Gauge& pending_denoise_steps;    // request-steps left over active and queued requests
};

}  // namespace smd::server

#endif  // SMD_SERVER_SERVER_METRICS_H_
