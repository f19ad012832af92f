// One split of a dataset (core/data/dataset_format.h) held in memory as tensors, and the
// random batches the trainers draw from it.
//
//   SMD_ASSIGN_OR_RETURN(MotionTrainingSet train, MotionTrainingSet::Load(dataset, "train", k));
//   std::mt19937_64 rng(seed);
//   MotionBatch batch = train.SampleBatch(rng, 32, 40, 120);
//
// Batches crop each window to a random length in [min_frames, max_frames] at a random
// offset, so the model sees variable lengths with padding; the crop's root translation is
// re-centred on its first frame (x and z; the height is kept), as the dataset does for
// whole windows (core/data/canonical_motion.h), and the crop is turned about +Y to face
// +Z at its first frame (FaceForward, core/model/root_trajectory.h), so a generated
// motion starts facing +Z, the body model's forward.
#ifndef SMD_CORE_TRAIN_MOTION_TRAINING_SET_H_
#define SMD_CORE_TRAIN_MOTION_TRAINING_SET_H_

#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <torch/torch.h>

#include "absl/status/statusor.h"
#include "core/data/dataset_format.h"

namespace smd {

struct TrainingSample {
  torch::Tensor rows;  // [F, k + 2, 3] float32, un-normalised x0
  int subject = -1;    // index into MotionTrainingSet::subjects()
  int action_id = -1;
  std::vector<std::string> captions;
};

struct TrainingSubject {
  std::string id;
  torch::Tensor tpose;  // [k, 3] canonical T-pose coefficients
  torch::Tensor posed;  // [P, k, 3] canonical posed meshes of this subject
};

struct MotionBatch {
  torch::Tensor x0;        // [B, F, k + 2, 3] un-normalised, zero in padded frames
  torch::Tensor mask;      // [B, F] bool
  torch::Tensor action;    // [B] int64, -1 if the sample has none
  std::vector<int> subject;
  std::vector<std::string> caption;  // one caption drawn per sample ("" if none)
};

class MotionTrainingSet {
 public:
  // Every sample of `split` with coefficient rows truncated to k (<= the dataset's k), and
  // the split's subjects. FAILED_PRECONDITION if the split has no samples.
  static absl::StatusOr<MotionTrainingSet> Load(const Dataset& dataset, const std::string& split,
                                                int k);

  // Only the subjects of `split` (what the shape trainer needs).
  static absl::StatusOr<std::vector<TrainingSubject>> LoadSubjects(const Dataset& dataset,
                                                                   const std::string& split, int k);

  int k() const { return k_; }
  const std::vector<TrainingSample>& samples() const { return samples_; }
  const std::vector<TrainingSubject>& subjects() const { return subjects_; }
  std::vector<std::string> AllCaptions() const;
  // Adds `more` to sample `index`'s captions (paraphrases). REQUIRES: index < samples().size().
  void AddCaptions(size_t index, const std::vector<std::string>& more);
  // Mean and std [3] of the root translation row in the denoiser's velocity form
  // (core/model/root_trajectory.h) over every frame but the first of every window (the
  // first is zero by construction); std floored at 1 mm so a still dataset stays finite.
  std::pair<torch::Tensor, torch::Tensor> RootVelocityStats() const;

  // Samples drawn uniformly with replacement; lengths uniform in [min_frames, max_frames]
  // (clamped to each window's length).
  MotionBatch SampleBatch(std::mt19937_64& rng, int batch, int min_frames, int max_frames) const;

 private:
  int k_ = 0;
  std::vector<TrainingSample> samples_;
  std::vector<TrainingSubject> subjects_;
};

}  // namespace smd

#endif  // SMD_CORE_TRAIN_MOTION_TRAINING_SET_H_
