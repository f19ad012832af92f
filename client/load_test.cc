#include "client/load_test.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>

#include "absl/strings/str_format.h"
#include "client/call_status.h"
#include "client/motion_call.h"

namespace smd::client {
namespace {

struct CallResult {
  int code = 0;  // gRPC status code, 0 OK
  int frames = 0;
  int attempts = 1;
  double latency = 0, first_chunk = 0, accepted = 0;
};

CallResult Call(const Connection& connection, const v1::GenerateMotionRequest& request) {
  CallResult r;
  absl::StatusOr<StreamedMotion> m = RunGenerateMotion(connection, request);
  if (!m.ok()) {
    r.code = static_cast<int>(m.status().code());
    return r;
  }
  r.frames = m->frames;
  r.attempts = m->attempts;
  r.latency = m->total_seconds;
  r.first_chunk = m->first_chunk_seconds;
  r.accepted = m->accepted_seconds;
  return r;
}

Percentiles Summarise(std::vector<double> v) {
  Percentiles p;
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  // Nearest rank: the smallest value with at least q of the samples at or below it.
  const auto at = [&](double q) {
    const size_t rank = static_cast<size_t>(std::ceil(q * v.size()));
    return v[std::clamp<size_t>(rank, 1, v.size()) - 1];
  };
  p.p50 = at(0.5);
  p.p90 = at(0.9);
  p.p99 = at(0.99);
  p.max = v.back();
  return p;
}

nlohmann::json ToJson(const Percentiles& p) {
  return {{"p50", p.p50}, {"p90", p.p90}, {"p99", p.p99}, {"max", p.max}};
}

}  // namespace

LoadTestReport RunLoadTest(const Connection& connection, const std::vector<v1::GenerateMotionRequest>& mix,
                           const LoadTestOptions& options) {
  std::vector<CallResult> results(options.requests);
  const auto start = std::chrono::steady_clock::now();
  if (options.concurrency > 0) {
    std::atomic<int> next{0};
    std::vector<std::thread> callers;
    for (int c = 0; c < options.concurrency; ++c) {
      callers.emplace_back([&] {
        for (int i = next++; i < options.requests; i = next++) results[i] = Call(connection, mix[i % mix.size()]);
      });
    }
    for (std::thread& t : callers) t.join();
  } else {
    // Open loop: call i starts at i / rate seconds, on its own thread, answered or not.
    std::vector<std::thread> calls;
    for (int i = 0; i < options.requests; ++i) {
      std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                std::chrono::duration<double>(i / options.rate)));
      calls.emplace_back([&, i] { results[i] = Call(connection, mix[i % mix.size()]); });
    }
    for (std::thread& t : calls) t.join();
  }
  LoadTestReport report;
  report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.mode = options.concurrency > 0 ? "closed" : "open";
  report.concurrency = options.concurrency;
  report.rate = options.rate;
  report.requests = options.requests;
  std::vector<double> latency, first_chunk, accepted;
  long frames = 0;
  for (const CallResult& r : results) {
    if (r.code != 0) {
      ++report.errors[CodeName(r.code)];
      continue;
    }
    ++report.ok;
    if (r.attempts > 1) ++report.retried;
    frames += r.frames;
    latency.push_back(r.latency);
    first_chunk.push_back(r.first_chunk);
    accepted.push_back(r.accepted);
  }
  report.calls_per_second = report.ok / report.wall_seconds;
  report.frames_per_second = frames / report.wall_seconds;
  report.latency = Summarise(latency);
  report.first_chunk = Summarise(first_chunk);
  report.accepted = Summarise(accepted);
  return report;
}

std::string LoadTestReport::Table() const {
  std::string out = mode == "closed" ? absl::StrFormat("closed loop, concurrency %d", concurrency)
                                     : absl::StrFormat("open loop, %.2f calls/s", rate);
  absl::StrAppendFormat(&out, ", %d calls in %.2f s\n", requests, wall_seconds);
  absl::StrAppendFormat(&out, "  ok %d (%d after a retry), errors %d", ok, retried, requests - ok);
  for (const auto& [code, n] : errors) absl::StrAppendFormat(&out, " (%s %d)", code, n);
  absl::StrAppendFormat(&out, "\n  throughput %.3f calls/s, %.1f frames/s\n", calls_per_second, frames_per_second);
  absl::StrAppendFormat(&out, "  %-12s %9s %9s %9s %9s\n", "seconds", "p50", "p90", "p99", "max");
  for (const auto& [name, p] : {std::pair<const char*, Percentiles>{"latency", latency},
                                {"first chunk", first_chunk}, {"accepted", accepted}}) {
    absl::StrAppendFormat(&out, "  %-12s %9.3f %9.3f %9.3f %9.3f\n", name, p.p50, p.p90, p.p99, p.max);
  }
  return out;
}

std::string LoadTestReport::Json() const {
  nlohmann::json j = {{"mode", mode},
                      {"requests", requests},
                      {"ok", ok},
                      {"retried", retried},
                      {"errors", errors},
                      {"wall_seconds", wall_seconds},
                      {"calls_per_second", calls_per_second},
                      {"frames_per_second", frames_per_second},
                      {"latency_seconds", ToJson(latency)},
                      {"first_chunk_seconds", ToJson(first_chunk)},
                      {"accepted_seconds", ToJson(accepted)}};
  if (mode == "closed") j["concurrency"] = concurrency;
  if (mode == "open") j["rate"] = rate;
  return j.dump(2) + "\n";
}

}  // namespace smd::client
