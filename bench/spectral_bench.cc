// Spectral basis and transform speed.
//
//   build/bench/smd_spectral_bench                       # everything (~5 min on 2 cores)
//   build/bench/smd_spectral_bench --benchmark_filter=MakeHuman
//
// The MakeHuman body comes from ../shared/data/makehuman (or $SMD_SHARED_DATA); its
// benchmarks report an error and are skipped when the assets are missing.
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <cstdlib>
#include <string>

#include "core/geometry/primitives.h"
#include "core/geometry/vertex_groups.h"
#include "core/spectral/laplacian.h"
#include "core/spectral/spectral_basis.h"
#include "core/spectral/tensor_transform.h"
#include "core/spectral/transform.h"
#include "core/util/blas_info.h"
#include "core/util/malloc_tuning.h"

namespace smd {
namespace {

std::string SharedData() {
  if (const char* dir = std::getenv("SMD_SHARED_DATA"); dir != nullptr) return dir;
  return std::string(SMD_SOURCE_DIR) + "/../shared/data";
}

const Mesh* MakeHumanBody() {
  static const absl::StatusOr<Mesh>* body = new absl::StatusOr<Mesh>(ReadMeshGroup(
      SharedData() + "/makehuman/3dobjs/base.obj",
      SharedData() + "/makehuman/mesh_metadata/basemesh_vertex_groups.json", "body"));
  return body->ok() ? &**body : nullptr;
}

// Spectra shift-invert on the 13,380-vertex body. Args: k, Lanczos subspace (0 = default).
void BM_BasisMakeHuman(benchmark::State& state) {
  const Mesh* body = MakeHumanBody();
  if (body == nullptr) return state.SkipWithError("MakeHuman assets not found");
  EigenSolverOptions options;
  options.k = static_cast<int>(state.range(0));
  options.subspace = static_cast<int>(state.range(1));
  options.method = EigenMethod::kSparse;
  for (auto _ : state) {
    absl::StatusOr<SpectralBasis> basis = ComputeSpectralBasis(*body, options);
    if (!basis.ok()) return state.SkipWithError(basis.status().ToString().c_str());
    benchmark::DoNotOptimize(basis->vectors.data());
  }
  state.counters["N"] = body->num_vertices();
}
BENCHMARK(BM_BasisMakeHuman)
    ->Args({256, 0})->Args({1024, 0})->Args({1024, 1536})->Args({2048, 0})
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// Spectra (k eigenpairs) against a dense LAPACK decomposition of every eigenpair, on
// icospheres small enough for the dense solver. Args: subdivisions, k.
void BasisOnSphere(benchmark::State& state, EigenMethod method) {
  const Mesh sphere = MakeIcosphere(static_cast<int>(state.range(0)));
  EigenSolverOptions options;
  options.method = method;
  options.k = method == EigenMethod::kDense ? sphere.num_vertices() : static_cast<int>(state.range(1));
  for (auto _ : state) {
    absl::StatusOr<SpectralBasis> basis = ComputeSpectralBasis(sphere, options);
    if (!basis.ok()) return state.SkipWithError(basis.status().ToString().c_str());
    benchmark::DoNotOptimize(basis->vectors.data());
  }
  state.counters["N"] = sphere.num_vertices();
  state.counters["k"] = options.k;
}
void BM_BasisSphereSpectra(benchmark::State& state) { BasisOnSphere(state, EigenMethod::kSparse); }
void BM_BasisSphereDenseFull(benchmark::State& state) { BasisOnSphere(state, EigenMethod::kDense); }
BENCHMARK(BM_BasisSphereSpectra)->Args({4, 256})->Args({5, 256})
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_BasisSphereDenseFull)->Args({4, 0})->Args({5, 0})
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// Forward/inverse transforms of a 196-frame sequence of the body at k = 1024 (the
// paper's longest HumanML3D motion), on Eigen matrices and on CPU tensors.
struct Sequence {
  SpectralBasis basis;
  FrameBatch frames;
  torch::Tensor basis_tensor, frames_tensor;
};

const Sequence* BodySequence() {
  static const Sequence* sequence = [] () -> const Sequence* {
    const Mesh* body = MakeHumanBody();
    if (body == nullptr) return nullptr;
    EigenSolverOptions options;
    options.k = 1024;
    absl::StatusOr<SpectralBasis> basis = ComputeSpectralBasis(*body, options);
    if (!basis.ok()) return nullptr;
    auto* s = new Sequence;
    s->basis = *std::move(basis);
    s->frames.resize(196, body->num_vertices() * 3);
    for (int f = 0; f < 196; ++f) {
      Vertices v = body->vertices;
      v.col(0).array() += 0.01f * f;
      s->frames.row(f) = Eigen::Map<const Eigen::RowVectorXf>(v.data(), v.size());
    }
    s->basis_tensor = *BasisTensor(s->basis, torch::kCPU);
    s->frames_tensor = torch::from_blob(s->frames.data(), {196, body->num_vertices(), 3}).clone();
    return s;
  }();
  return sequence;
}

void BM_TransformEigen(benchmark::State& state) {
  const Sequence* s = BodySequence();
  if (s == nullptr) return state.SkipWithError("MakeHuman assets not found");
  const FrameBatch coefficients = *SpectralForwardFrames(s->basis, s->frames);
  for (auto _ : state) {
    if (state.range(0) == 0) {
      benchmark::DoNotOptimize(SpectralForwardFrames(s->basis, s->frames)->data());
    } else {
      benchmark::DoNotOptimize(SpectralInverseFrames(s->basis, coefficients)->data());
    }
  }
  state.SetItemsProcessed(state.iterations() * 196);  // frames
  state.SetLabel(state.range(0) == 0 ? "forward" : "inverse");
}
BENCHMARK(BM_TransformEigen)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_TransformTensor(benchmark::State& state) {
  const Sequence* s = BodySequence();
  if (s == nullptr) return state.SkipWithError("MakeHuman assets not found");
  torch::NoGradGuard no_grad;
  const torch::Tensor coefficients = *SpectralForwardTensor(s->basis_tensor, s->frames_tensor);
  for (auto _ : state) {
    if (state.range(0) == 0) {
      benchmark::DoNotOptimize(SpectralForwardTensor(s->basis_tensor, s->frames_tensor)->data_ptr());
    } else {
      benchmark::DoNotOptimize(SpectralInverseTensor(s->basis_tensor, coefficients)->data_ptr());
    }
  }
  state.SetItemsProcessed(state.iterations() * 196);
  state.SetLabel(state.range(0) == 0 ? "forward" : "inverse");
}
BENCHMARK(BM_TransformTensor)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace smd

int main(int argc, char** argv) {
  smd::TuneMallocForLargeTensors();
  smd::LogBlasInfo();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
