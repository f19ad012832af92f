// smd-server's metrics as prometheus-cpp exposes them: every name, type, label and bucket
// that docs/API.md lists (dashboards, alerts and the autoscaler query them by name), and
// the endpoint on its own port with the load gauges read at scrape time.
#include <httplib.h>
#include <prometheus/text_serializer.h>

#include <atomic>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "server/metrics_endpoint.h"
#include "server/server_metrics.h"
#include "tests/server/metrics_scrape.h"

namespace smd::server {
namespace {

std::string Render(const ServerMetrics& metrics) {
  return prometheus::TextSerializer().Serialize(metrics.registry->Collect());
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

bool HasLine(const std::string& text, const std::string& line) {
  for (const std::string& l : Lines(text)) {
    if (l == line) return true;
  }
  return false;
}

// The "le" values of `name`'s buckets, in the order written.
std::vector<std::string> BucketBounds(const std::string& text, const std::string& name) {
  std::vector<std::string> bounds;
  const std::string prefix = name + "_bucket{le=\"";
  for (const std::string& l : Lines(text)) {
    if (l.rfind(prefix, 0) == 0) bounds.push_back(l.substr(prefix.size(), l.find('"', prefix.size()) - prefix.size()));
  }
  return bounds;
}

const std::vector<std::string> kLatencyBounds = {"0.001", "0.0025", "0.005", "0.01", "0.025", "0.05",
                                                 "0.1",   "0.25",   "0.5",   "1",    "2.5",   "5",
                                                 "10",    "30",     "60",    "120",  "+Inf"};

TEST(MetricsText, EveryNameTypeAndBucketOfTheApi) {
  ServerMetrics metrics({{"version", "0.1.0"}, {"model", "m.smdmodel"}, {"k", "256"}});
  const std::string text = Render(metrics);
  const std::map<std::string, std::string> types = {
      {"smd_requests_total", "counter"},
      {"smd_request_duration_seconds", "histogram"},
      {"smd_queue_duration_seconds", "histogram"},
      {"smd_time_to_first_chunk_seconds", "histogram"},
      {"smd_denoise_step_duration_seconds", "histogram"},
      {"smd_batch_rows", "histogram"},
      {"smd_denoise_steps_total", "counter"},
      {"smd_generated_frames_total", "counter"},
      {"smd_active_requests", "gauge"},
      {"smd_queued_requests", "gauge"},
      {"smd_pending_denoise_steps", "gauge"},
      {"smd_build_info", "gauge"}};
  int type_lines = 0;
  for (const std::string& l : Lines(text)) type_lines += l.rfind("# TYPE ", 0) == 0;
  EXPECT_EQ(type_lines, static_cast<int>(types.size())) << text;
  for (const auto& [name, type] : types) {
    EXPECT_TRUE(HasLine(text, "# TYPE " + name + " " + type)) << text;
  }
  for (const char* name : {"smd_request_duration_seconds", "smd_queue_duration_seconds",
                           "smd_time_to_first_chunk_seconds", "smd_denoise_step_duration_seconds"}) {
    EXPECT_EQ(BucketBounds(text, name), kLatencyBounds) << name;
    EXPECT_TRUE(HasLine(text, std::string(name) + "_count 0")) << text;
  }
  EXPECT_EQ(BucketBounds(text, "smd_batch_rows"),
            (std::vector<std::string>{"1", "2", "3", "4", "6", "8", "12", "16", "24", "32", "48", "64", "96",
                                      "128", "256", "+Inf"}));
  // Present before any traffic, so that rate() has a first sample.
  EXPECT_TRUE(HasLine(text, "smd_requests_total{code=\"OK\"} 0")) << text;
  EXPECT_TRUE(HasLine(text, "smd_build_info{k=\"256\",model=\"m.smdmodel\",version=\"0.1.0\"} 1")) << text;
  for (const char* gauge : {"smd_active_requests 0", "smd_queued_requests 0", "smd_pending_denoise_steps 0"}) {
    EXPECT_TRUE(HasLine(text, gauge)) << text;
  }
}

TEST(MetricsText, HistogramBucketsAreCumulativeWithLessOrEqualBounds) {
  ServerMetrics metrics({});
  for (double rows : {1.0, 3.0, 3.0, 5.0, 256.0, 300.0}) metrics.batch_rows.Observe(rows);
  const std::string text = Render(metrics);
  EXPECT_TRUE(HasLine(text, "smd_batch_rows_bucket{le=\"1\"} 1")) << text;    // 1 is <= 1
  EXPECT_TRUE(HasLine(text, "smd_batch_rows_bucket{le=\"2\"} 1")) << text;
  EXPECT_TRUE(HasLine(text, "smd_batch_rows_bucket{le=\"3\"} 3")) << text;
  EXPECT_TRUE(HasLine(text, "smd_batch_rows_bucket{le=\"4\"} 3")) << text;
  EXPECT_TRUE(HasLine(text, "smd_batch_rows_bucket{le=\"6\"} 4")) << text;
  EXPECT_TRUE(HasLine(text, "smd_batch_rows_bucket{le=\"256\"} 5")) << text;
  EXPECT_TRUE(HasLine(text, "smd_batch_rows_bucket{le=\"+Inf\"} 6")) << text;
  EXPECT_TRUE(HasLine(text, "smd_batch_rows_count 6")) << text;
  EXPECT_TRUE(HasLine(text, "smd_batch_rows_sum 568")) << text;
  metrics.request_duration.Observe(0.005);
  EXPECT_TRUE(HasLine(Render(metrics), "smd_request_duration_seconds_bucket{le=\"0.005\"} 1"));
}

TEST(MetricsText, CountersByCodeOnlyGoUp) {
  ServerMetrics metrics({});
  metrics.requests.WithLabel("OK").Increment();
  metrics.requests.WithLabel("OK").Increment();
  metrics.requests.WithLabel("INTERNAL").Increment();
  metrics.generated_frames.Increment(60);
  metrics.generated_frames.Increment(-5);  // ignored: counters never go down
  metrics.queued_requests.Set(-1.25);
  const std::string text = Render(metrics);
  EXPECT_TRUE(HasLine(text, "smd_requests_total{code=\"OK\"} 2")) << text;
  EXPECT_TRUE(HasLine(text, "smd_requests_total{code=\"INTERNAL\"} 1")) << text;
  EXPECT_TRUE(HasLine(text, "smd_generated_frames_total 60")) << text;
  EXPECT_TRUE(HasLine(text, "smd_queued_requests -1.25")) << text;
}

TEST(MetricsEndpoint, ServesOnAFreePortAndSetsGaugesAtScrapeTime) {
  ServerMetrics metrics({{"version", "0.1.0"}, {"k", "256"}});
  std::atomic<int> scrapes = 0;
  MetricsEndpoint endpoint(metrics.registry, [&] { metrics.pending_denoise_steps.Set(++scrapes * 10); });
  absl::StatusOr<int> port = endpoint.Start("127.0.0.1:0");
  ASSERT_TRUE(port.ok()) << port.status();
  ASSERT_GT(*port, 0);
  EXPECT_EQ(testing::Scrape(*port).at("smd_pending_denoise_steps"), 10);
  const std::map<std::string, double> second = testing::Scrape(*port);
  EXPECT_EQ(second.at("smd_pending_denoise_steps"), 20);  // read again, not cached
  EXPECT_EQ(second.at("smd_requests_total{code=\"OK\"}"), 0);
  EXPECT_EQ(second.at("smd_build_info{k=\"256\",version=\"0.1.0\"}"), 1);

  httplib::Client client("127.0.0.1", *port);
  httplib::Result other = client.Get("/");
  ASSERT_TRUE(other);
  EXPECT_EQ(other->status, 404);  // only /metrics

  // The port is taken: a second endpoint there says so instead of starting.
  MetricsEndpoint second_endpoint(metrics.registry, nullptr);
  absl::StatusOr<int> taken = second_endpoint.Start("127.0.0.1:" + std::to_string(*port));
  EXPECT_EQ(taken.status().code(), absl::StatusCode::kUnavailable) << taken.status();

  endpoint.Stop();
  EXPECT_FALSE(client.Get("/metrics"));  // nothing listens any more
  endpoint.Stop();                       // twice is harmless
}

TEST(MetricsEndpoint, RefusesAddressesItCannotServe) {
  ServerMetrics metrics({});
  MetricsEndpoint endpoint(metrics.registry, nullptr);
  for (const char* address : {"9464", "127.0.0.1:", "127.0.0.1:x", "127.0.0.1:70000", ":9464", "[::1]:0"}) {
    EXPECT_EQ(endpoint.Start(address).status().code(), absl::StatusCode::kInvalidArgument) << address;
  }
}

}  // namespace
}  // namespace smd::server
