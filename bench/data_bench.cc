// Dataset build throughput and where its time goes, on the procedural body (~7,000
// vertices) with procedural clips (4 s at 20 fps), k = 256:
//
//   BM_GenerateClip        motion generation (the procedural library)
//   BM_PoseClip            the batched forward pass of one clip
//   BM_CanonicaliseEncode  root separation + spectral transform + windowing of one clip
//   BM_EncodeShard         shard encoding (CRC included) of one clip's samples
//   BM_BuildDataset        the whole pipeline end to end, items = clips (clips/s)
#include <filesystem>

#include <ATen/Parallel.h>
#include <benchmark/benchmark.h>

#include "core/body/body_forward.h"
#include "core/body/procedural_body.h"
#include "core/data/canonical_motion.h"
#include "core/data/dataset_builder.h"
#include "core/data/dataset_format.h"
#include "core/data/procedural_source.h"
#include "core/motion/procedural_motion.h"
#include "core/spectral/basis_cache.h"

namespace smd {
namespace {

constexpr int kK = 256;

struct Setup {
  BodyModel body;
  SpectralBasis basis;
  BodyModelTensors* tensors = nullptr;
  MotionClip clip;
};

const Setup& GetSetup() {
  static const Setup* setup = [] {
    auto* s = new Setup;
    s->body = BuildProceduralBody().value();
    const char* home = std::getenv("HOME");
    const BasisCache cache(std::string(home != nullptr ? home : ".") + "/.cache/smd/basis");
    s->basis = cache.GetOrCompute(s->body.TemplateMesh(), {.k = kK}).value();
    s->tensors = new BodyModelTensors(BodyModelTensors::Create(s->body, c10::kCPU).value());
    const std::vector<float> shape(s->body.num_shape_components(), 0.3f);
    s->clip = GenerateProceduralClip(s->body, SampleProceduralSpec(Action::kWalk, shape, 7)).value();
    return s;
  }();
  return *setup;
}

void BM_GenerateClip(benchmark::State& state) {
  const Setup& s = GetSetup();
  const std::vector<float> shape(s.body.num_shape_components(), 0.3f);
  uint32_t seed = 0;
  for (auto _ : state) {
    const Action action = static_cast<Action>(seed % kNumActions);
    benchmark::DoNotOptimize(GenerateProceduralClip(s.body, SampleProceduralSpec(action, shape, seed++)));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GenerateClip)->Unit(benchmark::kMillisecond);

void BM_PoseClip(benchmark::State& state) {
  const Setup& s = GetSetup();
  for (auto _ : state) benchmark::DoNotOptimize(PoseClip(*s.tensors, s.clip));
  state.SetItemsProcessed(state.iterations());
  state.counters["frames"] = s.clip.num_frames();
}
BENCHMARK(BM_PoseClip)->Unit(benchmark::kMillisecond);

void BM_CanonicaliseEncode(benchmark::State& state) {
  const Setup& s = GetSetup();
  const PosedClip posed = PoseClip(*s.tensors, s.clip).value();
  for (auto _ : state) {
    const CanonicalFrames canon = CanonicaliseFrames(posed).value();
    for (int start : WindowStarts(canon.num_frames(), 120, 60)) {
      benchmark::DoNotOptimize(
          EncodeMotionSample(s.basis, canon, start, std::min(120, canon.num_frames())));
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CanonicaliseEncode)->Unit(benchmark::kMillisecond);

void BM_EncodeShard(benchmark::State& state) {
  const Setup& s = GetSetup();
  const CanonicalFrames canon = CanonicaliseFrames(PoseClip(*s.tensors, s.clip).value()).value();
  std::vector<SampleRecord> records;
  for (int start : WindowStarts(canon.num_frames(), 120, 60)) {
    SampleRecord r;
    r.sample_id = "bench@" + std::to_string(start);
    r.rows = EncodeMotionSample(s.basis, canon, start, std::min(120, canon.num_frames())).value().rows;
    records.push_back(std::move(r));
  }
  int64_t bytes = 0;
  for (auto _ : state) {
    const std::string encoded = EncodeShard(kK, records);
    bytes += static_cast<int64_t>(encoded.size());
    benchmark::DoNotOptimize(encoded.data());
  }
  state.SetBytesProcessed(bytes);
}
BENCHMARK(BM_EncodeShard)->Unit(benchmark::kMillisecond);

// Arg: worker threads. 2 subjects x 10 actions x 1 clip, written to a temporary directory.
void BM_BuildDataset(benchmark::State& state) {
  const Setup& s = GetSetup();
  const int threads = static_cast<int>(state.range(0));
  if (threads > 1) at::set_num_threads(1);
  ProceduralMotionSource source(s.body, {.num_subjects = 2, .clips_per_action = 1, .seed = 3});
  DatasetBuildOptions o;
  o.out_dir = (std::filesystem::temp_directory_path() / "smd_data_bench").string();
  o.k = kK;
  o.num_threads = threads;
  o.progress = false;
  o.split_ratios = {1.0, 0.0, 0.0};  // every subject in train: the stats need one
  DatasetBuildReport last;
  for (auto _ : state) {
    absl::StatusOr<DatasetBuildReport> r = BuildDataset(s.body, s.basis, source, o);
    if (!r.ok()) {
      state.SkipWithError(std::string(r.status().message()).c_str());
      return;
    }
    last = *r;
  }
  state.SetItemsProcessed(state.iterations() * source.num_clips());
  // Per clip, in milliseconds of thread time: where a build's time goes.
  const double per_clip = 1e3 / std::max<int64_t>(last.clips_read, 1);
  state.counters["source_ms"] = last.source_seconds * per_clip;
  state.counters["pose_ms"] = last.pose_seconds * per_clip;
  state.counters["transform_ms"] = last.transform_seconds * per_clip;
  state.counters["write_ms"] = last.write_seconds * per_clip;
  state.counters["MB"] = last.bytes / 1e6;
  std::filesystem::remove_all(o.out_dir);
}
BENCHMARK(BM_BuildDataset)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace smd

BENCHMARK_MAIN();
