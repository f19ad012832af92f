#include "server/server_metrics.h"

#include <stdexcept>
#include <string>

namespace smd::server {
namespace {

// Seconds from a millisecond to two minutes: interactive requests take 0.1-10 s on a CPU.
prometheus::Histogram::BucketBoundaries LatencyBuckets() {
  return {0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30, 60, 120};
}

// prometheus-cpp 1.0.1 writes HELP text as given; a newline in it would end the line.
const std::string& CheckedHelp(const std::string& help) {
  if (help.find('\n') != std::string::npos) throw std::invalid_argument("metric help has a newline: " + help);
  return help;
}

// One family with one unlabelled histogram (the registry refuses a name twice).
prometheus::Histogram& AddHistogram(prometheus::Registry& registry, const std::string& name,
                                    const std::string& help, prometheus::Histogram::BucketBoundaries bounds) {
  return prometheus::BuildHistogram().Name(name).Help(CheckedHelp(help)).Register(registry).Add({}, bounds);
}

prometheus::Counter& AddCounter(prometheus::Registry& registry, const std::string& name, const std::string& help) {
  return prometheus::BuildCounter().Name(name).Help(CheckedHelp(help)).Register(registry).Add({});
}

prometheus::Gauge& AddGauge(prometheus::Registry& registry, const std::string& name, const std::string& help) {
  return prometheus::BuildGauge().Name(name).Help(CheckedHelp(help)).Register(registry).Add({});
}

}  // namespace

ServerMetrics::ServerMetrics(const std::vector<std::pair<std::string, std::string>>& info)
    // Throw: a name registered twice is a bug here, not something to merge.
    : registry(std::make_shared<prometheus::Registry>(prometheus::Registry::InsertBehavior::Throw)),
      requests(prometheus::BuildCounter()
                   .Name("smd_requests_total")
                   .Help("GenerateMotion calls by final gRPC status code.")
                   .Register(*registry),
               "code"),
      request_duration(AddHistogram(*registry, "smd_request_duration_seconds",
                                    "GenerateMotion call duration, receipt to final status.", LatencyBuckets())),
      queue_duration(AddHistogram(*registry, "smd_queue_duration_seconds",
                                  "Time from admission to the queue to the first denoising step.",
                                  LatencyBuckets())),
      time_to_first_chunk(AddHistogram(*registry, "smd_time_to_first_chunk_seconds",
                                       "Time from receipt to the first MotionChunk.", LatencyBuckets())),
      step_duration(AddHistogram(*registry, "smd_denoise_step_duration_seconds",
                                 "Duration of one batched denoising step (one STAE forward).", LatencyBuckets())),
      batch_rows(AddHistogram(*registry, "smd_batch_rows", "STAE rows in one batched denoising step.",
                              {1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128, 256})),
      denoise_steps(AddCounter(*registry, "smd_denoise_steps_total", "Denoising steps done, counted per request.")),
      generated_frames(
          AddCounter(*registry, "smd_generated_frames_total", "Frames of successfully generated motions.")),
      active_requests(AddGauge(*registry, "smd_active_requests", "Requests being denoised.")),
      queued_requests(AddGauge(*registry, "smd_queued_requests", "Requests waiting for a slot.")),
      pending_denoise_steps(
          AddGauge(*registry, "smd_pending_denoise_steps",
                   "Denoising steps left over active and queued requests (the autoscaling signal).")) {
  requests.WithLabel("OK");  // present from the start, so rate() has a first sample
  // The build_info idiom: a constant gauge of 1 whose labels carry the facts.
  prometheus::Labels labels(info.begin(), info.end());
  prometheus::BuildGauge()
      .Name("smd_build_info")
      .Help("The server build and the model it serves.")
      .Register(*registry)
      .Add(labels)
      .Set(1);
}

}  // namespace smd::server
