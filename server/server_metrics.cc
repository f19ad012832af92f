#include "server/server_metrics.h"

namespace smd::server {
namespace {

// Seconds from a millisecond to two minutes: interactive requests take 0.1-10 s on a CPU.
std::vector<double> LatencyBuckets() {
  return {0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30, 60, 120};
}

}  // namespace

ServerMetrics::ServerMetrics(std::vector<std::pair<std::string, std::string>> info)
    : requests(registry.AddCounterFamily("smd_requests_total",
                                         "GenerateMotion calls by final gRPC status code.", "code")),
      request_duration(registry.AddHistogram("smd_request_duration_seconds",
                                             "GenerateMotion call duration, receipt to final status.",
                                             LatencyBuckets())),
      queue_duration(registry.AddHistogram("smd_queue_duration_seconds",
                                           "Time from admission to the queue to the first denoising step.",
                                           LatencyBuckets())),
      time_to_first_chunk(registry.AddHistogram("smd_time_to_first_chunk_seconds",
                                                "Time from receipt to the first MotionChunk.",
                                                LatencyBuckets())),
      step_duration(registry.AddHistogram("smd_denoise_step_duration_seconds",
                                          "Duration of one batched denoising step (one STAE forward).",
                                          LatencyBuckets())),
      batch_rows(registry.AddHistogram("smd_batch_rows", "STAE rows in one batched denoising step.",
                                       {1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128, 256})),
      denoise_steps(registry.AddCounter("smd_denoise_steps_total",
                                        "Denoising steps done, counted per request.")),
      generated_frames(registry.AddCounter("smd_generated_frames_total",
                                           "Frames of successfully generated motions.")),
      active_requests(registry.AddGauge("smd_active_requests", "Requests being denoised.")),
      queued_requests(registry.AddGauge("smd_queued_requests", "Requests waiting for a slot.")),
      pending_denoise_steps(registry.AddGauge(
          "smd_pending_denoise_steps",
          "Denoising steps left over active and queued requests (the autoscaling signal).")) {
  requests.WithLabel("OK");  // present from the start, so rate() has a first sample
  registry.AddInfo("smd_build_info", "The server build and the model it serves.", std::move(info));
}

}  // namespace smd::server
