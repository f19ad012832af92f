// Denoiser and sampler speed (issue "SMD model", item 11).
//
//   build/bench/smd_model_bench --model models/smd-default.smdmodel
//   build/bench/smd_model_bench --benchmark_filter=Forward
//
// BM_Sgemm measures this machine's float32 matrix-multiply peak (1024^3) in the same run,
// so the denoiser's GFLOP/s can be read as a fraction of it. BM_LoadBundle times loading
// the bundle (the target: under 2 s). BM_Sample reports wall time
// per generated motion: 60 frames, both guidance scales (3 model rows per motion), for
// each sampler and 1, 4 and 16 motions sampled together. --model defaults to the bundled
// model; the bundle's weights do not change the speed, only its sizes do.
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <cstring>
#include <string>

#include "absl/strings/str_cat.h"
#include "core/diffusion/sampler.h"
#include "core/model/model_bundle.h"
#include "core/model/motion_generator.h"
#include "core/util/blas_info.h"
#include "core/util/malloc_tuning.h"

namespace smd {
namespace {

std::string g_model = std::string(SMD_SOURCE_DIR) + "/models/smd-default.smdmodel";

ModelBundle* Bundle() {
  static ModelBundle* bundle = [] {
    absl::StatusOr<ModelBundle> b = LoadModelBundle(g_model, torch::kCPU);
    return b.ok() ? new ModelBundle(*std::move(b)) : nullptr;
  }();
  return bundle;
}

// Reading the bundle from disk into a ready model (what smd-server and smd generate do
// at start): the networks, the basis, the vocabulary and the WordNet mapper. The file's
// pages are in the page cache after the first iteration, as on a server that restarts.
void BM_LoadBundle(benchmark::State& state) {
  for (auto _ : state) {
    absl::StatusOr<ModelBundle> b = LoadModelBundle(g_model, torch::kCPU);
    if (!b.ok()) return state.SkipWithError("model bundle not found (--model)");
    benchmark::DoNotOptimize(b->config.k);
  }
}
BENCHMARK(BM_LoadBundle)->Iterations(3)->Unit(benchmark::kMillisecond);

// Multiply-adds of one denoiser forward over B motions of F frames (the layers of
// core/model/stae.cc and spectral_codec.cc; norms, activations and softmax left out).
double ForwardFlops(const StaeConfig& c, int64_t B, int64_t F) {
  const double R = c.k + 2, d = c.latent, ff = c.feedforward, K = c.codec.kernel;
  const double c1 = c.codec.channels1, c2 = c.codec.channels2, r1 = c.codec.rows1, r2 = c.codec.rows2;
  const double codec = R * c1 * 3 * K + c1 * R * r1 + r1 * c2 * c1 * K + c2 * r1 * r2 + c2 * r2 * d;
  const double S = F + 1;
  const double layer = 4 * d * d + 2 * d * ff + 2 * S * d;
  return 2.0 * B * (F * 2 * codec + S * c.layers * layer);
}

void BM_Sgemm(benchmark::State& state) {
  torch::Tensor a = torch::randn({1024, 1024}), b = torch::randn({1024, 1024});
  for (auto _ : state) benchmark::DoNotOptimize(torch::mm(a, b));
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * 1024 * 1024 * 1024 * state.iterations() / 1e9,
                                                 benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sgemm)->Unit(benchmark::kMillisecond);

// Args: rows B (motions x guidance rows), frames F.
void BM_Forward(benchmark::State& state) {
  ModelBundle* bundle = Bundle();
  if (bundle == nullptr) return state.SkipWithError("model bundle not found (--model)");
  const StaeConfig& c = bundle->config;
  const int64_t B = state.range(0), F = state.range(1);
  torch::NoGradGuard no_grad;
  StaeInput in;
  in.x_t = torch::randn({B, F, c.k + 2, 3});
  in.t = torch::full({B}, 500, torch::kInt64);
  in.frame_mask = torch::ones({B, F}, torch::kBool);
  in.dynamic = torch::randn({B, c.latent});
  in.keep_dynamic = torch::ones({B}, torch::kBool);
  in.shape = torch::randn({B, c.shape_dim});
  in.keep_shape = torch::ones({B}, torch::kBool);
  for (auto _ : state) benchmark::DoNotOptimize(bundle->stae->forward(in));
  state.counters["GFLOP/s"] = benchmark::Counter(ForwardFlops(c, B, F) * state.iterations() / 1e9,
                                                 benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Forward)->ArgsProduct({{1, 3, 4, 12, 16, 24, 32, 48}, {60}})->Unit(benchmark::kMillisecond);

// Args: sampler (0 DDPM, 1 DDIM), steps, motions sampled together.
void BM_Sample(benchmark::State& state) {
  ModelBundle* bundle = Bundle();
  if (bundle == nullptr) return state.SkipWithError("model bundle not found (--model)");
  const StaeConfig& c = bundle->config;
  const SamplerKind kind = state.range(0) == 0 ? SamplerKind::kDdpm : SamplerKind::kDdim;
  const int steps = static_cast<int>(state.range(1));
  const int64_t B = state.range(2), F = 60;
  MotionGenerator gen(bundle);
  SamplingPlan plan = *SamplingPlan::Create(gen.schedule(), {kind, steps});
  torch::NoGradGuard no_grad;
  torch::Tensor z_d = torch::randn({B, c.latent}), z_s = torch::randn({B, c.shape_dim});
  for (auto _ : state) {
    torch::Tensor x = torch::randn({B, F, c.k + 2, 3});
    for (int i = 0; i < plan.num_steps(); ++i) {
      std::vector<DenoiseItem> items;
      for (int64_t b = 0; b < B; ++b) items.push_back({x[b], plan.timestep(i), z_d[b], z_s[b], {0.85f, 0.7f}});
      torch::Tensor x0 = torch::stack(*GuidedPredictions(*bundle, items));
      x = plan.Step(i, x, x0, plan.NeedsNoise(i) ? torch::randn_like(x) : torch::Tensor());
    }
    benchmark::DoNotOptimize(x);
  }
  state.counters["s/motion"] = benchmark::Counter(
      static_cast<double>(B), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(absl::StrCat(SamplerKindName(kind), "-", steps, " x", B));
}
BENCHMARK(BM_Sample)
    ->Args({0, 1000, 1})
    ->Args({0, 100, 1})->Args({0, 100, 4})->Args({0, 100, 16})
    ->Args({1, 50, 1})->Args({1, 50, 4})->Args({1, 50, 16})
    ->Args({1, 20, 1})->Args({1, 20, 4})->Args({1, 20, 16})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace smd

int main(int argc, char** argv) {
  smd::TuneMallocForLargeTensors();
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--model=", 8) == 0) smd::g_model = argv[i] + 8;
  }
  smd::LogBlasInfo();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
