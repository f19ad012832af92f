// Real motion as `smd eval motion` reads it: one split's clips of the procedural motion
// library (or of real capture), each cut to a fixed length, with what the generator is asked for (captions,
// action, body) and what generated motion is measured against (evaluator features, joints,
// physical metrics, ground speed, spectral coefficients).
//
//   EvalClipOptions o;                         // 100 subjects, 1 clip per action, 60 frames
//   SMD_ASSIGN_OR_RETURN(std::vector<EvalClip> test,
//                        ProceduralEvalClips(body, tensors, skeleton, Split::kTest, o, &model));
//
// Subjects are split as the dataset and the evaluator split them (core/data/split.h), so
// the test split's bodies are ones neither the evaluator nor a model trained on smd's
// procedural dataset saw.
#ifndef SMD_CORE_EVAL_EVAL_CLIPS_H_
#define SMD_CORE_EVAL_EVAL_CLIPS_H_

#include <cstdint>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "absl/status/statusor.h"
#include "core/body/body_forward.h"
#include "core/body/body_model.h"
#include "core/data/motion_source.h"
#include "core/data/split.h"
#include "core/eval/motion_features.h"
#include "core/eval/physical_metrics.h"

namespace smd {

struct EvalClip {
  std::string id;
  std::string action;                 // the library's action, e.g. "walk"
  std::vector<std::string> captions;  // at least one
  Eigen::VectorXf shape;              // the subject's shape coefficients
  double fps = 20;
  FeatureRows features;  // MotionFeatures [frames - 1, 263]
  FeatureRows joints;    // [frames, 3J] regressed from the posed meshes, world metres
  double ground_speed = 0;  // m/s, core/eval/ground_speed.h
  // With a model (ProceduralEvalClips' `model`), as its generated motion is measured:
  PhysicalMetrics physical;   // of the posed meshes on the ground
  torch::Tensor coefficients; // [frames, k, 3] CPU float32: U^T of the root-removed meshes
};

struct EvalClipOptions {
  int subjects = 100;         // procedural subjects; the split keeps about a tenth for test
  int clips_per_action = 1;
  uint64_t seed = 1;          // the evaluator's training library (smd train-evaluator --seed)
  int frames = 60;            // every clip is cut to its first `frames` frames; shorter ones are left out
  // > 0: at most this many, spread evenly over the library's order (fewer if some are
  // shorter than `frames`).
  int max_clips = 0;
};

// What a model's output is measured with: its basis [N, k] (any device) and foot vertices.
struct EvalModelBody {
  torch::Tensor basis;
  std::vector<std::vector<int>> feet;
};

// The clips of `split` (with their captions). INVALID_ARGUMENT for options out of range;
// the library's, posing and feature errors otherwise, naming the clip.
absl::StatusOr<std::vector<EvalClip>> ProceduralEvalClips(const BodyModel& body, const BodyModelTensors& tensors,
                                                          const FeatureSkeleton& skeleton, Split split,
                                                          const EvalClipOptions& options,
                                                          const EvalModelBody* model = nullptr);

// One source's clips split as Real needs them: all of its test split, and as many of its
// train split (Real's FID reference), thinned evenly.
struct EvalClipSplits {
  std::vector<EvalClip> test, train;
};

// The clips of any source (real capture: BvhDirectorySource), split by each clip's subject
// as the dataset splits them and cut to `frames`; clips without a caption or shorter than
// `frames` are left out. Reads every clip of the source once. `model`, when given, is
// measured on the test clips. Errors as ProceduralEvalClips'.
absl::StatusOr<EvalClipSplits> SourceEvalClips(const MotionSource& source, const BodyModel& body,
                                               const BodyModelTensors& tensors, const FeatureSkeleton& skeleton,
                                               int frames, const EvalModelBody* model = nullptr);

}  // namespace smd

#endif  // SMD_CORE_EVAL_EVAL_CLIPS_H_
