#include "core/eval/eval_clips.h"

#include "absl/strings/str_cat.h"
#include "core/data/canonical_motion.h"
#include "core/data/procedural_source.h"
#include "core/eval/clip_features.h"
#include "core/eval/evaluator_networks.h"
#include "core/eval/ground_speed.h"
#include "core/util/status_macros.h"
#include "core/util/torch_status.h"

namespace smd {
namespace {

MotionClip FirstFrames(MotionClip clip, int frames) {
  clip.root_translation = RowMatrixXf(clip.root_translation.topRows(frames));
  clip.joint_rotations = RowMatrixXf(clip.joint_rotations.topRows(frames));
  return clip;
}

// The canonical coefficients [F, k, 3] (CPU) of the root-removed meshes.
absl::StatusOr<torch::Tensor> CanonicalCoefficients(const PosedClip& posed, const torch::Tensor& basis) {
  SMD_ASSIGN_OR_RETURN(CanonicalFrames canon, CanonicaliseFrames(posed));
  torch::Tensor c;
  SMD_RETURN_IF_ERROR(TorchCall("coefficients", [&] {
    torch::NoGradGuard no_grad;
    const int64_t F = canon.num_frames(), N = basis.size(0);
    torch::Tensor v = torch::from_blob(canon.vertices.data(), {F, N, 3}, torch::kFloat32).to(basis.device());
    c = torch::einsum("nk,fnc->fkc", {basis, v}).to(torch::kCPU).contiguous();
  }));
  return c;
}

// One clip, already cut to its length, as EvalClip.
absl::StatusOr<EvalClip> MakeEvalClip(const MotionClip& clip, const BodyModel& body, const BodyModelTensors& tensors,
                                      const FeatureSkeleton& skeleton, const EvalModelBody* model) {
  SMD_ASSIGN_OR_RETURN(PosedClip posed, PoseClip(tensors, clip));
  EvalClip e;
  e.id = clip.id;
  e.action = clip.action;
  e.captions = clip.captions;
  e.shape = Eigen::Map<const Eigen::VectorXf>(clip.shape.data(), static_cast<Eigen::Index>(clip.shape.size()));
  e.fps = clip.fps;
  e.joints = RegressedJoints(body, posed.vertices);
  SMD_ASSIGN_OR_RETURN(e.features, MotionFeatures(e.joints, clip.fps, body.parents, skeleton,
                                                  absl::StrCat("clip ", clip.id)));
  e.ground_speed = GroundSpeed(clip.root_translation, clip.fps);
  if (model != nullptr) {
    SMD_ASSIGN_OR_RETURN(e.physical, ComputePhysicalMetrics(posed.vertices, body.num_vertices(), model->feet));
    SMD_ASSIGN_OR_RETURN(e.coefficients, CanonicalCoefficients(posed, model->basis));
  }
  return e;
}

// At most `max_clips` (> 0) of `items`, spread evenly over their order; all of them otherwise.
template <typename T>
std::vector<T> Thinned(std::vector<T> items, int max_clips) {
  if (max_clips <= 0 || static_cast<int64_t>(items.size()) <= max_clips) return items;
  std::vector<T> thinned;
  for (int i = 0; i < max_clips; ++i) thinned.push_back(std::move(items[i * items.size() / max_clips]));
  return thinned;
}

}  // namespace

absl::StatusOr<std::vector<EvalClip>> ProceduralEvalClips(const BodyModel& body, const BodyModelTensors& tensors,
                                                          const FeatureSkeleton& skeleton, Split split,
                                                          const EvalClipOptions& options,
                                                          const EvalModelBody* model) {
  if (options.subjects < 1 || options.clips_per_action < 1 || options.frames < 2 * kMovementStride ||
      options.max_clips < 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "evaluation clips: subjects and clips per action must be >= 1, frames >= ", 2 * kMovementStride,
        ", max clips >= 0; got ", options.subjects, ", ", options.clips_per_action, ", ", options.frames, ", ",
        options.max_clips));
  }
  const ProceduralMotionSource source(body, {.num_subjects = options.subjects,
                                             .clips_per_action = options.clips_per_action,
                                             .seed = options.seed});
  // Which library clips: those of the split's subjects, thinned evenly to max_clips. The
  // library is subject-major, so the subject is known before a clip is generated.
  const int64_t per_subject = source.num_clips() / options.subjects;
  std::vector<int64_t> indices;
  for (int64_t i = 0; i < source.num_clips(); ++i) {
    if (AssignSplit(ProceduralMotionSource::SubjectId(static_cast<int>(i / per_subject)), SplitRatios{}) == split) {
      indices.push_back(i);
    }
  }
  indices = Thinned(std::move(indices), options.max_clips);
  std::vector<EvalClip> clips;
  for (int64_t i : indices) {
    SMD_ASSIGN_OR_RETURN(MotionClip whole, source.Clip(i));
    if (whole.captions.empty() || whole.num_frames() < options.frames) continue;
    SMD_ASSIGN_OR_RETURN(EvalClip e, MakeEvalClip(FirstFrames(std::move(whole), options.frames), body, tensors,
                                                  skeleton, model));
    clips.push_back(std::move(e));
  }
  return clips;
}

absl::StatusOr<EvalClipSplits> SourceEvalClips(const MotionSource& source, const BodyModel& body,
                                               const BodyModelTensors& tensors, const FeatureSkeleton& skeleton,
                                               int frames, const EvalModelBody* model) {
  if (frames < 2 * kMovementStride) {
    return absl::InvalidArgumentError(
        absl::StrCat("evaluation clips: frames must be >= ", 2 * kMovementStride, "; got ", frames));
  }
  // A file source knows a clip's subject only once the clip is read: read each once and
  // keep it for its split.
  std::vector<MotionClip> test, train;
  for (int64_t i = 0; i < source.num_clips(); ++i) {
    SMD_ASSIGN_OR_RETURN(MotionClip clip, source.Clip(i));
    if (clip.captions.empty() || clip.num_frames() < frames) continue;
    const Split split = AssignSplit(clip.subject, SplitRatios{});
    if (split == Split::kTest) test.push_back(FirstFrames(std::move(clip), frames));
    if (split == Split::kTrain) train.push_back(FirstFrames(std::move(clip), frames));
  }
  train = Thinned(std::move(train), static_cast<int>(test.size()));
  EvalClipSplits out;
  for (const MotionClip& clip : test) {
    SMD_ASSIGN_OR_RETURN(EvalClip e, MakeEvalClip(clip, body, tensors, skeleton, model));
    out.test.push_back(std::move(e));
  }
  for (const MotionClip& clip : train) {
    SMD_ASSIGN_OR_RETURN(EvalClip e, MakeEvalClip(clip, body, tensors, skeleton, nullptr));
    out.train.push_back(std::move(e));
  }
  return out;
}

}  // namespace smd
