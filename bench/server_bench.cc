// smd-server under load, against the same work done offline (docs/PERFORMANCE.md):
//
//   build/bench/smd_server_bench [--model FILE] [--frames 60] [--steps 20] [--requests 2]
//
// For each serving mode (step-level batching with --max_rows, and one request at a time:
// --max_rows 3, the rows of a single request) it starts a real smd-server process and runs
// closed-loop clients at concurrency 1, 4 and 16; each client sends --requests generations
// back to back (60 frames, DDIM, both guidance scales, coefficients out). It reports
// samples/s, p50/p99 latency, time to first chunk, and at concurrency 1 how soon Accepted
// and the first Progress arrive. The offline figure is the batched sampler in-process
// (GuidedPredictions + SamplingPlan over 16 motions, no server), the ceiling the server's
// samples/s is compared with.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <grpcpp/grpcpp.h>
#include <torch/torch.h>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "core/model/model_bundle.h"
#include "core/model/motion_generator.h"
#include "core/util/malloc_tuning.h"
#include "smd/v1/smd.grpc.pb.h"
#include "tests/server/server_process.h"

ABSL_FLAG(std::string, model, std::string(SMD_SOURCE_DIR) + "/models/smd-default.smdmodel", "model bundle");
ABSL_FLAG(int, frames, 60, "frames per motion");
ABSL_FLAG(int, steps, 20, "DDIM steps per motion");
ABSL_FLAG(int, requests, 2, "generations each client sends, one after another");
ABSL_FLAG(int, max_rows, 48, "the batching server's --max_rows");
ABSL_FLAG(std::string, concurrency, "1,4,16", "client counts to measure");

namespace smd {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

struct Sample {
  bool ok = false;
  double latency = 0, first_chunk = 0, accepted = 0, first_progress = 0;
};

Sample Generate(v1::MotionService::Stub& stub, const v1::GenerateMotionRequest& request) {
  grpc::ClientContext context;
  const Clock::time_point start = Clock::now();
  Sample s;
  auto reader = stub.GenerateMotion(&context, request);
  v1::GenerateMotionResponse response;
  while (reader->Read(&response)) {
    const double t = Seconds(Clock::now() - start);
    if (response.has_accepted() && s.accepted == 0) s.accepted = t;
    if (response.has_progress() && s.first_progress == 0) s.first_progress = t;
    if (response.has_chunk() && s.first_chunk == 0) s.first_chunk = t;
  }
  s.ok = reader->Finish().ok();
  s.latency = Seconds(Clock::now() - start);
  return s;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5));
  return v[i];
}

struct Row {
  std::string mode;
  int concurrency = 0;
  double samples_per_second = 0, p50 = 0, p99 = 0, first_chunk_p50 = 0, accepted = 0, first_progress = 0;
  int errors = 0;
};

Row RunLoad(const std::string& mode, v1::MotionService::Stub& stub, const v1::GenerateMotionRequest& request,
            int concurrency, int per_client) {
  std::mutex mu;
  std::vector<Sample> samples;
  const Clock::time_point start = Clock::now();
  std::vector<std::thread> clients;
  for (int c = 0; c < concurrency; ++c) {
    clients.emplace_back([&, c] {
      for (int i = 0; i < per_client; ++i) {
        v1::GenerateMotionRequest r = request;
        r.set_seed(1000 * c + i);
        Sample s = Generate(stub, r);
        std::lock_guard<std::mutex> lock(mu);
        samples.push_back(s);
      }
    });
  }
  for (std::thread& t : clients) t.join();
  const double wall = Seconds(Clock::now() - start);
  Row row{mode, concurrency};
  std::vector<double> latency, first_chunk, accepted, progress;
  for (const Sample& s : samples) {
    if (!s.ok) {
      ++row.errors;
      continue;
    }
    latency.push_back(s.latency);
    first_chunk.push_back(s.first_chunk);
    accepted.push_back(s.accepted);
    progress.push_back(s.first_progress);
  }
  row.samples_per_second = latency.size() / wall;
  row.p50 = Percentile(latency, 0.5);
  row.p99 = Percentile(latency, 0.99);
  row.first_chunk_p50 = Percentile(first_chunk, 0.5);
  row.accepted = Percentile(accepted, 0.5);
  row.first_progress = Percentile(progress, 0.5);
  return row;
}

// The same motions sampled in-process, 16 at a time: the ceiling for the server.
double OfflineSamplesPerSecond(const std::string& model, const v1::GenerateMotionRequest& request, int motions,
                               double* step_seconds) {
  ModelBundle bundle = *LoadModelBundle(model, torch::kCPU);
  MotionGenerator generator(&bundle);
  SamplingPlan plan = *SamplingPlan::Create(generator.schedule(), {SamplerKind::kDdim, request.steps()});
  torch::NoGradGuard no_grad;
  const torch::Tensor z_s = *generator.ShapeEmbedding(bundle.body.TemplateMesh().vertices);
  const torch::Tensor z_d = *generator.TextEmbedding(request.text());
  const int64_t F = request.frames(), rows = bundle.config.k + 2;
  auto run = [&] {
    torch::Tensor x = torch::randn({motions, F, rows, 3});
    for (int i = 0; i < plan.num_steps(); ++i) {
      std::vector<DenoiseItem> items;
      for (int b = 0; b < motions; ++b) items.push_back({x[b], plan.timestep(i), z_d, z_s, {0.85f, 0.7f}});
      x = plan.Step(i, x, torch::stack(*GuidedPredictions(bundle, items)), torch::Tensor());
    }
    for (int b = 0; b < motions; ++b) {
      if (!DecodeSample(bundle, x[b]).ok()) std::abort();
    }
  };
  run();  // warm-up
  const Clock::time_point start = Clock::now();
  run();
  const double seconds = Seconds(Clock::now() - start);
  *step_seconds = seconds / plan.num_steps();
  return motions / seconds;
}

int Main() {
  const std::string model = absl::GetFlag(FLAGS_model);
  std::vector<int> concurrency;
  for (absl::string_view c : absl::StrSplit(absl::GetFlag(FLAGS_concurrency), ',')) {
    concurrency.push_back(std::stoi(std::string(c)));
  }
  v1::GenerateMotionRequest request;
  request.set_text("a person walks forward");
  request.set_frames(absl::GetFlag(FLAGS_frames));
  request.set_sampler(v1::SAMPLER_DDIM);
  request.set_steps(absl::GetFlag(FLAGS_steps));
  request.mutable_outputs()->set_coefficients(true);

  std::vector<Row> rows;
  const int max_rows = absl::GetFlag(FLAGS_max_rows);
  for (const auto& [mode, mode_rows] : std::vector<std::pair<std::string, int>>{
           {absl::StrFormat("step-level batching (max_rows %d)", max_rows), max_rows},
           {"one request at a time (max_rows 3)", 3}}) {
    testing::ServerProcess server({"--model", model, "--max_rows", std::to_string(mode_rows), "--max_queue",
                                   "256", "--log_level", "warn"});
    if (!server.Start()) {
      std::fprintf(stderr, "server_bench: %s\n", server.error().c_str());
      return 1;
    }
    auto stub = v1::MotionService::NewStub(server.Channel());
    grpc::ClientContext body_context;
    v1::Body body;
    if (!stub->GetBody(&body_context, {}, &body).ok()) return 1;
    request.mutable_body()->set_vertices(body.vertices());
    for (int c : concurrency) {
      std::fprintf(stderr, "server_bench: %s, concurrency %d ...\n", mode.c_str(), c);
      rows.push_back(RunLoad(mode, *stub, request, c, absl::GetFlag(FLAGS_requests)));
    }
    server.Terminate();
  }
  double offline_step = 0;
  const int offline_motions = *std::max_element(concurrency.begin(), concurrency.end());
  std::fprintf(stderr, "server_bench: offline batched sampler, %d motions ...\n", offline_motions);
  const double offline = OfflineSamplesPerSecond(model, request, offline_motions, &offline_step);

  std::printf("%d frames, DDIM-%d, both guidance scales (3 rows per request), %d requests per client\n\n",
              request.frames(), request.steps(), absl::GetFlag(FLAGS_requests));
  std::printf("| serving | clients | samples/s | vs offline | p50 latency | p99 latency | first chunk p50 | "
              "Accepted | first Progress | errors |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const Row& r : rows) {
    std::printf("| %s | %d | %.2f | %.0f %% | %.2f s | %.2f s | %.2f s | %.1f ms | %.0f ms | %d |\n", r.mode.c_str(),
                r.concurrency, r.samples_per_second, 100 * r.samples_per_second / offline, r.p50, r.p99,
                r.first_chunk_p50, 1000 * r.accepted, 1000 * r.first_progress, r.errors);
  }
  std::printf("| offline batched sampler, in-process | %d at once | %.2f | 100 %% | | | | | | |\n",
              offline_motions, offline);
  std::printf("\noffline: %.0f ms per denoising step over %d motions\n", 1000 * offline_step, offline_motions);
  // rows: every concurrency batched, then every concurrency one at a time.
  for (size_t i = 0; i < concurrency.size(); ++i) {
    const Row& batched = rows[i];
    const Row& single = rows[i + concurrency.size()];
    std::printf("batching / one-at-a-time at %d clients: %.2fx samples/s, p50 latency %.2fx\n",
                batched.concurrency, batched.samples_per_second / single.samples_per_second,
                batched.p50 / single.p50);
  }
  return 0;
}

}  // namespace
}  // namespace smd

int main(int argc, char** argv) {
  smd::TuneMallocForLargeTensors();
  absl::ParseCommandLine(argc, argv);
  return smd::Main();
}
