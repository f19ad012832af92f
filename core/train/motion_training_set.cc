#include "core/train/motion_training_set.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "core/model/root_trajectory.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

// [rows, C] float rows (frame-major, row, axis with C = R * 3) -> [F, R', 3], keeping the
// first k of `data_k` coefficient rows and the last `extra` rows.
torch::Tensor TruncateRows(const FrameBatch& rows, int data_k, int k, int extra) {
  const int64_t F = rows.rows(), R = data_k + extra;
  torch::Tensor all =
      torch::from_blob(const_cast<float*>(rows.data()), {F, R, 3}, torch::kFloat32);
  if (k == data_k) return all.clone();
  return torch::cat({all.slice(1, 0, k), all.slice(1, data_k, R)}, 1).contiguous();
}

}  // namespace

absl::StatusOr<std::vector<TrainingSubject>> MotionTrainingSet::LoadSubjects(
    const Dataset& dataset, const std::string& split, int k) {
  const int data_k = dataset.manifest().k;
  if (k < 1 || k > data_k) {
    return absl::InvalidArgumentError(
        absl::StrCat("model k = ", k, " exceeds the dataset's k = ", data_k));
  }
  SMD_ASSIGN_OR_RETURN(std::vector<SubjectRecord> subjects, dataset.ReadSubjects());
  std::vector<TrainingSubject> out;
  for (const SubjectRecord& s : subjects) {
    if (s.split != split) continue;
    TrainingSubject t;
    t.id = s.subject;
    t.tpose = TruncateRows(s.tpose, data_k, k, 0)[0];
    t.posed = TruncateRows(s.posed, data_k, k, 0);
    out.push_back(std::move(t));
  }
  if (out.empty()) {
    return absl::FailedPreconditionError(
        absl::StrCat(dataset.directory(), ": the ", split, " split has no subjects"));
  }
  return out;
}

absl::StatusOr<MotionTrainingSet> MotionTrainingSet::Load(const Dataset& dataset,
                                                          const std::string& split, int k) {
  const int data_k = dataset.manifest().k;
  if (k < 1 || k > data_k) {
    return absl::InvalidArgumentError(
        absl::StrCat("model k = ", k, " exceeds the dataset's k = ", data_k));
  }
  MotionTrainingSet set;
  set.k_ = k;
  SMD_ASSIGN_OR_RETURN(set.subjects_, LoadSubjects(dataset, split, k));
  std::map<std::string, int> subject_index;
  for (size_t i = 0; i < set.subjects_.size(); ++i) {
    subject_index[set.subjects_[i].id] = static_cast<int>(i);
  }
  for (int shard = 0; shard < dataset.num_shards(); ++shard) {
    if (dataset.manifest().shards[shard].split != split) continue;
    SMD_ASSIGN_OR_RETURN(std::vector<SampleRecord> records, dataset.ReadShard(shard));
    for (SampleRecord& r : records) {
      auto it = subject_index.find(r.subject);
      if (it == subject_index.end()) {
        return absl::DataLossError(absl::StrCat(dataset.directory(), ": sample ", r.sample_id,
                                                " names subject ", r.subject,
                                                " that is not in the ", split, " split"));
      }
      TrainingSample s;
      s.rows = TruncateRows(r.rows, data_k, k, 2);
      s.subject = it->second;
      s.action_id = r.action_id;
      s.captions = std::move(r.captions);
      set.samples_.push_back(std::move(s));
    }
  }
  if (set.samples_.empty()) {
    return absl::FailedPreconditionError(
        absl::StrCat(dataset.directory(), ": the ", split, " split has no samples"));
  }
  return set;
}

void MotionTrainingSet::AddCaptions(size_t index, const std::vector<std::string>& more) {
  std::vector<std::string>& captions = samples_[index].captions;
  captions.insert(captions.end(), more.begin(), more.end());
}

std::vector<std::string> MotionTrainingSet::AllCaptions() const {
  std::vector<std::string> all;
  for (const TrainingSample& s : samples_) all.insert(all.end(), s.captions.begin(), s.captions.end());
  return all;
}

std::pair<torch::Tensor, torch::Tensor> MotionTrainingSet::RootVelocityStats() const {
  std::vector<torch::Tensor> rows;
  for (const TrainingSample& s : samples_) {
    if (s.rows.size(0) > 1) rows.push_back(ToRootVelocity(s.rows).select(1, k_ + 1).slice(0, 1));
  }
  if (rows.empty()) return {torch::zeros({3}), torch::ones({3})};
  torch::Tensor all = torch::cat(rows, 0);  // [frames, 3]
  return {all.mean(0), all.std(0).clamp_min(1e-3)};
}

MotionBatch MotionTrainingSet::SampleBatch(std::mt19937_64& rng, int batch, int min_frames,
                                           int max_frames) const {
  std::vector<int> index(batch), length(batch), offset(batch);
  int longest = 1;
  for (int b = 0; b < batch; ++b) {
    index[b] = std::uniform_int_distribution<int>(0, static_cast<int>(samples_.size()) - 1)(rng);
    const int F = static_cast<int>(samples_[index[b]].rows.size(0));
    const int hi = std::min(max_frames, F), lo = std::min(min_frames, hi);
    length[b] = std::uniform_int_distribution<int>(lo, hi)(rng);
    offset[b] = std::uniform_int_distribution<int>(0, F - length[b])(rng);
    longest = std::max(longest, length[b]);
  }
  MotionBatch out;
  out.x0 = torch::zeros({batch, longest, k_ + 2, 3});
  out.mask = torch::zeros({batch, longest}, torch::kBool);
  out.action = torch::empty({batch}, torch::kInt64);
  for (int b = 0; b < batch; ++b) {
    const TrainingSample& s = samples_[index[b]];
    torch::Tensor crop = s.rows.slice(0, offset[b], offset[b] + length[b]).clone();
    // Re-centre the ground-plane translation on the crop's first frame.
    torch::Tensor translation = crop.select(1, k_ + 1);  // [L, 3] view
    torch::Tensor origin = translation[0].clone();
    origin[1] = 0;
    translation.sub_(origin);
    // And turn it to face +Z at its start (core/model/root_trajectory.h FaceForward says why).
    out.x0[b].slice(0, 0, length[b]).copy_(FaceForward(crop));
    out.mask[b].slice(0, 0, length[b]).fill_(true);
    out.action[b] = s.action_id;
    out.subject.push_back(s.subject);
    out.caption.push_back(
        s.captions.empty()
            ? std::string()
            : s.captions[std::uniform_int_distribution<size_t>(0, s.captions.size() - 1)(rng)]);
  }
  return out;
}

}  // namespace smd
