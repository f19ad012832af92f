// The Prometheus text format as smd-server writes it.
#include "server/metrics.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace smd::server {
namespace {

bool Has(const std::string& text, const std::string& line) {
  return text.find(line + "\n") != std::string::npos;
}

TEST(MetricsText, HistogramBucketsAreCumulativeWithLessOrEqualBounds) {
  MetricsRegistry registry;
  Histogram& h = registry.AddHistogram("x_seconds", "X.", {0.005, 1, 2.5});
  for (double v : {0.001, 0.005, 0.5, 1.0, 3.0, 100.0}) h.Observe(v);
  const std::string text = registry.Render();
  EXPECT_TRUE(Has(text, "# TYPE x_seconds histogram")) << text;
  EXPECT_TRUE(Has(text, "x_seconds_bucket{le=\"0.005\"} 2")) << text;  // 0.005 is <= 0.005
  EXPECT_TRUE(Has(text, "x_seconds_bucket{le=\"1\"} 4")) << text;
  EXPECT_TRUE(Has(text, "x_seconds_bucket{le=\"2.5\"} 4")) << text;
  EXPECT_TRUE(Has(text, "x_seconds_bucket{le=\"+Inf\"} 6")) << text;
  EXPECT_TRUE(Has(text, "x_seconds_count 6")) << text;
  EXPECT_TRUE(Has(text, "x_seconds_sum 104.506")) << text;
}

TEST(MetricsText, CountersGaugesFamiliesAndInfo) {
  MetricsRegistry registry;
  Counter& c = registry.AddCounter("c_total", "A counter\nwith a newline.");
  CounterFamily& f = registry.AddCounterFamily("r_total", "By code.", "code");
  Gauge& g = registry.AddGauge("g", "A gauge.");
  registry.AddInfo("build_info", "Build.", {{"version", "0.1"}, {"model", "a \"b\" \\c"}});
  c.Increment(2);
  c.Increment(-5);  // ignored: counters never go down
  f.WithLabel("OK").Increment();
  f.WithLabel("OK").Increment();
  f.WithLabel("INTERNAL").Increment();
  g.Set(-1.25);
  const std::string text = registry.Render();
  EXPECT_TRUE(Has(text, "# HELP c_total A counter\\nwith a newline.")) << text;
  EXPECT_TRUE(Has(text, "c_total 2")) << text;
  EXPECT_TRUE(Has(text, "r_total{code=\"OK\"} 2")) << text;
  EXPECT_TRUE(Has(text, "r_total{code=\"INTERNAL\"} 1")) << text;
  EXPECT_TRUE(Has(text, "g -1.25")) << text;
  EXPECT_TRUE(Has(text, "build_info{version=\"0.1\",model=\"a \\\"b\\\" \\\\c\"} 1")) << text;
}

TEST(MetricsText, RejectsBadNamesDuplicatesAndUnsortedBounds) {
  MetricsRegistry registry;
  EXPECT_THROW(registry.AddCounter("1bad", "."), std::invalid_argument);
  EXPECT_THROW(registry.AddCounter("has-dash", "."), std::invalid_argument);
  registry.AddCounter("ok_total", ".");
  EXPECT_THROW(registry.AddGauge("ok_total", "."), std::invalid_argument);
  EXPECT_THROW(registry.AddHistogram("h", ".", {2, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace smd::server
