#include "core/data/dataset_builder.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/body/body_forward.h"
#include "core/body/body_model_file.h"
#include "core/data/canonical_motion.h"
#include "core/data/clip_resample.h"
#include "core/data/dataset_format.h"
#include "core/data/mirror.h"
#include "core/data/progress.h"
#include "core/util/checksum.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"
#include "spdlog/spdlog.h"

namespace smd {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// One subject-variant (original or mirror) of one clip, ready to be written.
struct ClipVariant {
  std::string subject;
  std::string clip_id;
  std::string action;
  std::vector<float> shape;
  std::vector<std::string> captions;
  std::vector<MotionSample> windows;
  std::vector<int> starts;
  FrameBatch posed_coefficients;  // [1, k * 3] the clip's middle frame, canonical
  FrameBatch tpose_coefficients;  // [1, k * 3] the subject's T-pose, canonical
};

struct ClipResult {
  bool dropped = false;
  std::vector<ClipVariant> variants;
  double source_s = 0, pose_s = 0, transform_s = 0;
};

// What every worker shares: constant during the build.
struct BuildContext {
  const BodyModel* body;
  const BodyModelTensors* tensors;
  const SpectralBasis* basis;  // truncated to options.k
  const MotionSource* source;
  const DatasetBuildOptions* options;
};

absl::StatusOr<ClipVariant> EncodeVariant(const BuildContext& ctx, const MotionClip& clip,
                                          const PosedClip& posed, const PosedClip& tpose) {
  ClipVariant v;
  v.subject = clip.subject;
  v.clip_id = clip.id;
  v.action = clip.action;
  v.shape = clip.shape;
  v.captions = clip.captions;
  SMD_ASSIGN_OR_RETURN(CanonicalFrames canon, CanonicaliseFrames(posed));
  v.starts = WindowStarts(posed.num_frames(), ctx.options->window, ctx.options->stride);
  const int length = std::min(posed.num_frames(), ctx.options->window);
  for (int start : v.starts) {
    SMD_ASSIGN_OR_RETURN(MotionSample s, EncodeMotionSample(*ctx.basis, canon, start, length));
    v.windows.push_back(std::move(s));
  }
  SMD_ASSIGN_OR_RETURN(MotionSample middle,
                       EncodeMotionSample(*ctx.basis, canon, posed.num_frames() / 2, 1));
  v.posed_coefficients = middle.rows.leftCols(Eigen::Index{ctx.basis->k()} * 3);
  SMD_ASSIGN_OR_RETURN(CanonicalFrames tcanon, CanonicaliseFrames(tpose));
  SMD_ASSIGN_OR_RETURN(MotionSample t, EncodeMotionSample(*ctx.basis, tcanon, 0, 1));
  v.tpose_coefficients = t.rows.leftCols(Eigen::Index{ctx.basis->k()} * 3);
  return v;
}

absl::StatusOr<ClipResult> MakeClip(const BuildContext& ctx, int64_t index) {
  ClipResult result;
  Clock::time_point t = Clock::now();
  SMD_ASSIGN_OR_RETURN(MotionClip raw, ctx.source->Clip(index));
  result.source_s = Since(t);

  t = Clock::now();
  if (raw.id.empty()) raw.id = absl::StrCat(ctx.source->name(), "/", index);
  if (raw.subject.empty()) raw.subject = raw.id;
  SMD_ASSIGN_OR_RETURN(MotionClip clip, ResampleClip(raw, ctx.options->fps));
  if (clip.num_frames() < static_cast<int>(std::ceil(ctx.options->min_seconds * ctx.options->fps))) {
    result.dropped = true;
    result.pose_s = Since(t);
    return result;
  }
  SMD_ASSIGN_OR_RETURN(PosedClip posed, PoseClip(*ctx.tensors, clip));
  // The subject's T-pose: its shape, every rotation and the translation zero.
  MotionClip rest = clip;
  rest.root_translation = RowMatrixXf::Zero(1, 3);
  rest.joint_rotations = RowMatrixXf::Zero(1, clip.joint_rotations.cols());
  SMD_ASSIGN_OR_RETURN(PosedClip tpose, PoseClip(*ctx.tensors, rest));
  result.pose_s = Since(t);

  t = Clock::now();
  SMD_ASSIGN_OR_RETURN(ClipVariant original, EncodeVariant(ctx, clip, posed, tpose));
  result.variants.push_back(std::move(original));
  if (ctx.options->mirror) {
    // Mirrored in the vertex domain (the true reflection of the posed meshes), with the
    // mirrored clip only for its ids and captions.
    SMD_ASSIGN_OR_RETURN(MotionClip mclip, MirrorMotionClip(clip, ctx.body->joint_mirror));
    SMD_ASSIGN_OR_RETURN(PosedClip mposed, MirrorPosedClip(posed, ctx.body->vertex_mirror));
    SMD_ASSIGN_OR_RETURN(PosedClip mtpose, MirrorPosedClip(tpose, ctx.body->vertex_mirror));
    SMD_ASSIGN_OR_RETURN(ClipVariant mirrored, EncodeVariant(ctx, mclip, mposed, mtpose));
    result.variants.push_back(std::move(mirrored));
  }
  result.transform_s = Since(t);
  return result;
}

absl::Status CheckOptions(const BodyModel& body, const SpectralBasis& basis,
                          const DatasetBuildOptions& o) {
  if (o.out_dir.empty()) return absl::InvalidArgumentError("dataset build: no output directory");
  if (o.k < 1 || o.k > basis.k()) {
    return absl::InvalidArgumentError(
        absl::StrCat("dataset build: k = ", o.k, " but the basis has k = ", basis.k()));
  }
  if (basis.num_vertices != body.num_vertices()) {
    return absl::InvalidArgumentError(absl::StrCat("dataset build: the basis is for ",
                                                   basis.num_vertices, " vertices, the body has ",
                                                   body.num_vertices()));
  }
  if (!(o.fps > 0) || o.window < 1 || o.stride < 1 || o.num_threads < 1 || o.shard_bytes < 1 ||
      o.min_seconds < 0 || o.posed_per_subject < 0) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "dataset build: bad options fps %g window %d stride %d threads %d", o.fps, o.window,
        o.stride, o.num_threads));
  }
  if (o.mirror && (body.vertex_mirror.empty() || body.joint_mirror.empty())) {
    return absl::InvalidArgumentError(
        absl::StrCat("dataset build: --mirror needs the body's mirror maps; ", body.id,
                     " has none"));
  }
  return ValidateSplitRatios(o.split_ratios);
}

// Removes what a previous build left, manifest first.
absl::Status ClearOutput(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return absl::InternalError(absl::StrCat(dir, ": cannot create: ", ec.message()));
  std::filesystem::remove(std::filesystem::path(dir) / kManifestFileName, ec);
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (absl::EndsWith(entry.path().filename().string(), ".smdshard")) {
      std::filesystem::remove(entry.path(), ec);
    }
  }
  return absl::OkStatus();
}

// The main thread's state: open shards, counts, statistics, subjects.
class DatasetWriter {
 public:
  DatasetWriter(const DatasetBuildOptions& options, std::vector<std::string> actions)
      : options_(options), k_(options.k), action_names_(std::move(actions)) {
    const size_t values = (size_t{static_cast<size_t>(k_)} + 2) * 3;
    sum_.assign(values, 0.0);
    sum_sq_.assign(values, 0.0);
  }

  absl::Status Add(const ClipVariant& v) {
    const Split split = AssignSplit(v.subject, options_.split_ratios);
    const int s = static_cast<int>(split);
    SplitCounts& counts = counts_[SplitName(split)];
    const int action_id = ActionId(v.action);
    ++counts.clips;
    if (subject_index_.count(v.subject) == 0) {
      subject_index_[v.subject] = subjects_.size();
      SubjectRecord rec;
      rec.subject = v.subject;
      rec.split = SplitName(split);
      rec.shape = v.shape;
      rec.tpose = v.tpose_coefficients;
      rec.posed.resize(0, Eigen::Index{k_} * 3);
      subjects_.push_back(std::move(rec));
      ++counts.subjects;
    }
    SubjectRecord& subject = subjects_[subject_index_[v.subject]];
    if (subject.posed.rows() < options_.posed_per_subject) {
      subject.posed.conservativeResize(subject.posed.rows() + 1, Eigen::NoChange);
      subject.posed.bottomRows(1) = v.posed_coefficients;
    }
    for (size_t w = 0; w < v.windows.size(); ++w) {
      SampleRecord rec;
      rec.sample_id = absl::StrCat(v.clip_id, "@", v.starts[w]);
      rec.subject = v.subject;
      rec.clip_id = v.clip_id;
      rec.action_id = action_id;
      rec.first_frame = v.starts[w];
      rec.captions = v.captions;
      rec.ground_origin = v.windows[w].ground_origin;
      rec.rows = v.windows[w].rows;
      ++counts.samples;
      counts.frames += rec.num_frames();
      if (action_id >= 0) ++counts.samples_per_action[action_names_[action_id]];
      if (split == Split::kTrain) Accumulate(rec.rows);
      pending_bytes_[s] += static_cast<int64_t>(rec.rows.size()) * 4 + 256;
      pending_[s].push_back(std::move(rec));
      if (pending_bytes_[s] >= options_.shard_bytes) SMD_RETURN_IF_ERROR(Flush(split));
    }
    return absl::OkStatus();
  }

  absl::Status Flush(Split split) {
    const int s = static_cast<int>(split);
    if (pending_[s].empty()) return absl::OkStatus();
    const Clock::time_point t = Clock::now();
    ShardInfo info;
    info.file = absl::StrFormat("%s-%05d.smdshard", SplitName(split), shard_counts_[s]++);
    info.split = SplitName(split);
    info.records = static_cast<int64_t>(pending_[s].size());
    for (const SampleRecord& r : pending_[s]) info.frames += r.num_frames();
    const std::string bytes = EncodeShard(k_, pending_[s]);
    info.bytes = bytes.size();
    info.crc32 = Crc32(bytes.data(), bytes.size());
    SMD_RETURN_IF_ERROR(WriteFileAtomically(Path(info.file), bytes));
    bytes_written_ += static_cast<int64_t>(bytes.size());
    shards_.push_back(std::move(info));
    pending_[s].clear();
    pending_bytes_[s] = 0;
    write_seconds_ += Since(t);
    return absl::OkStatus();
  }

  // Writes the remaining shards, the subjects and stats files, then the manifest.
  absl::Status Finish(DatasetManifest manifest) {
    for (Split split : {Split::kTrain, Split::kVal, Split::kTest}) SMD_RETURN_IF_ERROR(Flush(split));
    if (stats_frames_ == 0) {
      return absl::FailedPreconditionError(
          "dataset build: no sample is in the training split (too few subjects for the split "
          "ratios?); the normalisation statistics need one");
    }
    const Clock::time_point t = Clock::now();
    NormalizationStats stats;
    stats.k = k_;
    stats.frames = stats_frames_;
    stats.mean.resize(static_cast<Eigen::Index>(sum_.size()));
    stats.std.resize(static_cast<Eigen::Index>(sum_.size()));
    for (size_t i = 0; i < sum_.size(); ++i) {
      const double mean = sum_[i] / stats_frames_;
      const double var = std::max(0.0, sum_sq_[i] / stats_frames_ - mean * mean);
      stats.mean(i) = static_cast<float>(mean);
      stats.std(i) = std::max(static_cast<float>(std::sqrt(var)), kMinStd);
    }
    const std::string stats_bytes = EncodeStats(stats);
    const std::string subject_bytes = EncodeSubjects(k_, subjects_);
    SMD_RETURN_IF_ERROR(WriteFileAtomically(Path(kStatsFileName), stats_bytes));
    SMD_RETURN_IF_ERROR(WriteFileAtomically(Path(kSubjectsFileName), subject_bytes));
    manifest.stats_bytes = stats_bytes.size();
    manifest.stats_crc32 = Crc32(stats_bytes.data(), stats_bytes.size());
    manifest.subjects_bytes = subject_bytes.size();
    manifest.subjects_crc32 = Crc32(subject_bytes.data(), subject_bytes.size());
    manifest.action_names = action_names_;
    for (const char* name : {"train", "val", "test"}) manifest.splits[name] = counts_[name];
    manifest.shards = shards_;
    if (manifest.capture.has_value()) {
      // What the plan's training samples (before mirroring) make of those written.
      const double capture = static_cast<double>(manifest.capture->samples["train"]) *
                             (options_.mirror ? 2 : 1);
      const int64_t all = counts_["train"].samples;
      manifest.capture->train_fraction = all > 0 ? capture / all : 0.0;
    }
    const std::string json = ManifestToJson(manifest);
    SMD_RETURN_IF_ERROR(WriteFileAtomically(Path(kManifestFileName), json));
    bytes_written_ += static_cast<int64_t>(stats_bytes.size() + subject_bytes.size() + json.size());
    write_seconds_ += Since(t);
    return absl::OkStatus();
  }

  int64_t bytes_written() const { return bytes_written_; }
  double write_seconds() const { return write_seconds_; }
  int64_t num_subjects() const { return static_cast<int64_t>(subjects_.size()); }

 private:
  int ActionId(const std::string& action) {
    if (action.empty()) return -1;
    const auto it = std::find(action_names_.begin(), action_names_.end(), action);
    if (it != action_names_.end()) return static_cast<int>(it - action_names_.begin());
    action_names_.push_back(action);
    return static_cast<int>(action_names_.size()) - 1;
  }

  void Accumulate(const FrameBatch& rows) {
    for (Eigen::Index f = 0; f < rows.rows(); ++f) {
      const float* r = rows.row(f).data();
      for (size_t i = 0; i < sum_.size(); ++i) {
        sum_[i] += r[i];
        sum_sq_[i] += double{r[i]} * r[i];
      }
    }
    stats_frames_ += rows.rows();
  }

  std::string Path(const std::string& file) const {
    return (std::filesystem::path(options_.out_dir) / file).string();
  }

  const DatasetBuildOptions& options_;
  const int k_;
  std::vector<std::string> action_names_;
  std::map<std::string, SplitCounts> counts_;
  std::vector<SubjectRecord> subjects_;
  std::map<std::string, size_t> subject_index_;
  std::vector<SampleRecord> pending_[kNumSplits];
  int64_t pending_bytes_[kNumSplits] = {0, 0, 0};
  int shard_counts_[kNumSplits] = {0, 0, 0};
  std::vector<ShardInfo> shards_;
  std::vector<double> sum_, sum_sq_;
  int64_t stats_frames_ = 0;
  int64_t bytes_written_ = 0;
  double write_seconds_ = 0;
};

}  // namespace

std::vector<int> WindowStarts(int frames, int window, int stride) {
  if (frames <= window) return {0};
  std::vector<int> starts;
  for (int s = 0; s + window <= frames; s += stride) starts.push_back(s);
  if (starts.back() + window < frames) starts.push_back(frames - window);
  return starts;
}

absl::StatusOr<DatasetBuildReport> BuildDataset(const BodyModel& body, const SpectralBasis& basis,
                                                const MotionSource& source,
                                                const DatasetBuildOptions& options) {
  SMD_RETURN_IF_ERROR(CheckOptions(body, basis, options));
  const Clock::time_point start = Clock::now();
  SMD_RETURN_IF_ERROR(ClearOutput(options.out_dir));
  SMD_ASSIGN_OR_RETURN(BodyModelTensors tensors, BodyModelTensors::Create(body, c10::kCPU));
  const SpectralBasis truncated = basis.k() == options.k ? basis : basis.Truncated(options.k);
  const BuildContext ctx{&body, &tensors, &truncated, &source, &options};

  DatasetManifest manifest;
  manifest.source = source.name();
  manifest.body_model_id = body.id;
  manifest.body_model_hash = BodyModelHash(body);
  manifest.basis_topology_hash = basis.topology_hash;
  manifest.num_vertices = body.num_vertices();
  manifest.k = options.k;
  manifest.fps = options.fps;
  manifest.window = options.window;
  manifest.stride = options.stride;
  manifest.seed = options.seed;
  manifest.mirrored = options.mirror;
  manifest.split_ratios[0] = options.split_ratios.train;
  manifest.split_ratios[1] = options.split_ratios.val;
  manifest.split_ratios[2] = options.split_ratios.test;
  manifest.capture = options.capture;

  DatasetWriter writer(options, source.ActionNames());
  DatasetBuildReport report;
  const int64_t total = source.num_clips();
  ProgressBar bar({.total = total, .unit = "clips", .label = "building", .enabled = options.progress});
  // Clips are made in batches by the workers and consumed in index order by this thread,
  // which bounds memory to one batch of results and keeps the output order fixed.
  const int64_t batch = 4 * int64_t{options.num_threads};
  for (int64_t first = 0; first < total; first += batch) {
    const int64_t count = std::min(batch, total - first);
    std::vector<absl::StatusOr<ClipResult>> results(static_cast<size_t>(count),
                                                    absl::UnknownError("not made"));
    std::atomic<int64_t> next{0};
    auto work = [&] {
      for (int64_t i = next++; i < count; i = next++) {
        results[static_cast<size_t>(i)] = MakeClip(ctx, first + i);
        bar.Add(1);
      }
    };
    std::vector<std::thread> threads;
    const int workers = static_cast<int>(std::min<int64_t>(options.num_threads, count));
    for (int t = 1; t < workers; ++t) threads.emplace_back(work);
    work();
    for (std::thread& t : threads) t.join();
    for (absl::StatusOr<ClipResult>& r : results) {
      SMD_RETURN_IF_ERROR(r.status());
      ++report.clips_read;
      report.source_seconds += r->source_s;
      report.pose_seconds += r->pose_s;
      report.transform_seconds += r->transform_s;
      if (r->dropped) {
        ++report.clips_dropped;
        continue;
      }
      ++report.clips_used;
      for (const ClipVariant& v : r->variants) {
        SMD_RETURN_IF_ERROR(writer.Add(v));
        report.samples += static_cast<int64_t>(v.windows.size());
        for (const MotionSample& s : v.windows) report.frames += s.num_frames();
      }
    }
  }
  bar.Finish();
  SMD_RETURN_IF_ERROR(writer.Finish(std::move(manifest)));
  report.bytes = writer.bytes_written();
  report.write_seconds = writer.write_seconds();
  report.subjects = writer.num_subjects();
  report.wall_seconds = Since(start);
  spdlog::info("dataset {}: {} clips ({} dropped), {} samples, {} subjects, {:.1f} MB in {:.1f} s",
               options.out_dir, report.clips_used, report.clips_dropped, report.samples,
               report.subjects, report.bytes / 1e6, report.wall_seconds);
  return report;
}

}  // namespace smd
