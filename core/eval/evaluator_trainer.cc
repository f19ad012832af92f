#include "core/eval/evaluator_trainer.h"

#include <algorithm>
#include <cstring>
#include <random>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/data/progress.h"
#include "core/eval/embedding_metrics.h"
#include "core/util/status_macros.h"
#include "core/util/torch_status.h"

namespace smd {
namespace {

namespace F = torch::nn::functional;

struct Batch {
  torch::Tensor features;  // [B, W, D] normalised, zero past each length
  torch::Tensor lengths;   // [B] int64, multiples of kMovementStride
  torch::Tensor actions;   // [B] int64, -1 for none
  torch::Tensor same;      // [B, B] bool: the same caption
  std::vector<std::string> captions;
};

absl::Status Validate(const std::vector<EvaluatorClip>& train, const EvaluatorTrainConfig& c) {
  if (c.window < kMovementStride || c.window % kMovementStride != 0 || c.batch < 2 || c.autoencoder_steps < 0 ||
      c.steps < 0 || !(c.lr > 0) || !(c.temperature > 0) || !(c.action_weight >= 0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "evaluator training config: window must be a positive multiple of ", kMovementStride,
        ", batch >= 2, steps >= 0, lr and temperature > 0, action_weight >= 0"));
  }
  if (train.size() < 2) return absl::InvalidArgumentError("evaluator training: fewer than 2 training clips");
  return absl::OkStatus();
}

absl::Status ValidateClips(const std::vector<EvaluatorClip>& clips, const MotionEvaluator& e) {
  for (const EvaluatorClip& clip : clips) {
    if (clip.captions.empty()) return absl::InvalidArgumentError(absl::StrCat("clip ", clip.id, ": no caption"));
    if (clip.features.cols() != kMotionFeatureWidth || clip.features.rows() < kMovementStride) {
      return absl::InvalidArgumentError(absl::StrCat("clip ", clip.id, ": features [", clip.features.rows(), ", ",
                                                     clip.features.cols(), "]; need [>= ", kMovementStride, ", ",
                                                     kMotionFeatureWidth, "]"));
    }
    if (clip.action < -1 || clip.action >= static_cast<int>(e.action_names.size())) {
      return absl::InvalidArgumentError(absl::StrCat("clip ", clip.id, ": action ", clip.action,
                                                     " is not one of the evaluator's ", e.action_names.size()));
    }
  }
  return absl::OkStatus();
}

size_t Draw(std::mt19937& rng, size_t n) { return static_cast<size_t>(rng()) % n; }

// Row `b` of a batch: `clip`'s frames [start, start + length) into features [B, W, D].
void PutWindow(const EvaluatorClip& clip, int start, int length, int b, torch::Tensor& features) {
  float* row = features[b].data_ptr<float>();
  std::memcpy(row, clip.features.row(start).data(), sizeof(float) * length * kMotionFeatureWidth);
}

// Random windows (starts == nullptr) or each clip's first window, with caption 0.
Batch MakeBatch(const std::vector<const EvaluatorClip*>& clips, const std::vector<int>& starts,
                const std::vector<int>& caption_index, int window, const MotionEvaluator& e) {
  const int64_t B = static_cast<int64_t>(clips.size());
  Batch batch;
  torch::Tensor features = torch::zeros({B, window, kMotionFeatureWidth});
  std::vector<int64_t> lengths(B), actions(B);
  for (int64_t b = 0; b < B; ++b) {
    const EvaluatorClip& clip = *clips[b];
    const int length = std::min<int>(static_cast<int>(clip.features.rows()), window) / kMovementStride * kMovementStride;
    PutWindow(clip, starts[b], length, static_cast<int>(b), features);
    lengths[b] = length;
    actions[b] = clip.action;
    batch.captions.push_back(clip.captions[caption_index[b]]);
  }
  batch.lengths = torch::tensor(lengths, torch::kInt64).to(e.device());
  batch.features = e.Normalize(features, batch.lengths);
  batch.actions = torch::tensor(actions, torch::kInt64).to(e.device());
  torch::Tensor same = torch::zeros({B, B}, torch::kBool);
  for (int64_t i = 0; i < B; ++i) {
    for (int64_t j = 0; j < B; ++j) same[i][j] = batch.captions[i] == batch.captions[j];
  }
  batch.same = same.to(e.device());
  return batch;
}

Batch RandomBatch(const std::vector<EvaluatorClip>& train, const EvaluatorTrainConfig& c, const MotionEvaluator& e,
                  std::mt19937& rng) {
  std::vector<const EvaluatorClip*> clips;
  std::vector<int> starts, captions;
  for (int b = 0; b < c.batch; ++b) {
    const EvaluatorClip& clip = train[Draw(rng, train.size())];
    const int T = static_cast<int>(clip.features.rows());
    const int length = std::min(T, c.window) / kMovementStride * kMovementStride;
    clips.push_back(&clip);
    starts.push_back(static_cast<int>(Draw(rng, T - length + 1)));
    captions.push_back(static_cast<int>(Draw(rng, clip.captions.size())));
  }
  return MakeBatch(clips, starts, captions, c.window, e);
}

// Mean over valid frames and features of the smooth L1 between `a` and `b` [B, W, D].
torch::Tensor MaskedSmoothL1(const torch::Tensor& a, const torch::Tensor& b, const torch::Tensor& lengths) {
  const int64_t W = a.size(1);
  const torch::Tensor valid = (torch::arange(W, lengths.options()).unsqueeze(0) < lengths.unsqueeze(1)).unsqueeze(2);
  const torch::Tensor per = F::smooth_l1_loss(a, b, F::SmoothL1LossFuncOptions().reduction(torch::kNone));
  return (per * valid).sum() / (valid.sum() * a.size(2)).clamp_min(1);
}

std::vector<torch::Tensor> Parameters(const std::vector<torch::nn::Module*>& modules) {
  std::vector<torch::Tensor> out;
  for (torch::nn::Module* m : modules) {
    for (const torch::Tensor& p : m->parameters()) out.push_back(p);
  }
  return out;
}

void SetStatistics(const std::vector<EvaluatorClip>& train, MotionEvaluator* e) {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(kMotionFeatureWidth), squares = sum;
  int64_t frames = 0;
  for (const EvaluatorClip& clip : train) {
    const Eigen::MatrixXd f = clip.features.cast<double>();
    sum += f.colwise().sum().transpose();
    squares += f.array().square().colwise().sum().matrix().transpose();
    frames += f.rows();
  }
  const Eigen::VectorXd mean = sum / frames;
  // A floor on the spread: constant features (a contact never made) would divide by 0.
  const Eigen::VectorXf spread =
      ((squares / frames - mean.cwiseProduct(mean)).cwiseMax(0.0).cwiseSqrt().cwiseMax(1e-3)).cast<float>();
  const Eigen::VectorXf meanf = mean.cast<float>();
  e->feature_mean = torch::from_blob(const_cast<float*>(meanf.data()), {kMotionFeatureWidth}).clone().to(e->device());
  e->feature_std = torch::from_blob(const_cast<float*>(spread.data()), {kMotionFeatureWidth}).clone().to(e->device());
}

// Test-set numbers (EvaluatorTrainReport), in eval mode.
void Evaluate(const std::vector<EvaluatorClip>& test, int window, MotionEvaluator* e, EvaluatorTrainReport* r) {
  if (test.empty()) return;
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> motion, text, predicted;
  for (size_t first = 0; first < test.size(); first += 64) {
    std::vector<const EvaluatorClip*> clips;
    for (size_t i = first; i < std::min(test.size(), first + 64); ++i) clips.push_back(&test[i]);
    const std::vector<int> zeros(clips.size(), 0);
    const Batch batch = MakeBatch(clips, zeros, zeros, window, *e);
    motion.push_back(e->motion->Embed(e->movement->Encode(batch.features), MovementLengths(batch.lengths)));
    text.push_back(e->EmbedTexts(batch.captions));
    predicted.push_back(e->classifier->Logits(motion.back()).argmax(1).to(torch::kCPU));
  }
  const torch::Tensor labels = torch::cat(predicted);
  int64_t with_action = 0, correct = 0;
  for (size_t i = 0; i < test.size(); ++i) {
    if (test[i].action < 0) continue;
    ++with_action;
    correct += labels[static_cast<int64_t>(i)].item<int64_t>() == test[i].action ? 1 : 0;
  }
  if (test.size() >= 32) {
    r->test_top3 = RetrievalPrecisionOf(ToEmbeddings(torch::cat(motion)), ToEmbeddings(torch::cat(text)), 32, 1)->top[2];
  }
  r->test_action_accuracy = with_action > 0 ? static_cast<double>(correct) / with_action : 0;
}

}  // namespace

absl::StatusOr<EvaluatorTrainReport> TrainMotionEvaluator(const std::vector<EvaluatorClip>& train,
                                                          const std::vector<EvaluatorClip>& test,
                                                          const EvaluatorTrainConfig& c,
                                                          MotionEvaluator* e, bool show_progress) {
  SMD_RETURN_IF_ERROR(Validate(train, c));
  SMD_RETURN_IF_ERROR(ValidateClips(train, *e));
  SMD_RETURN_IF_ERROR(ValidateClips(test, *e));
  SetStatistics(train, e);
  torch::manual_seed(c.seed);
  std::mt19937 rng(c.seed);
  EvaluatorTrainReport report;
  ProgressBar bar({.total = c.autoencoder_steps + c.steps, .unit = "steps", .label = "train-evaluator",
                   .enabled = show_progress});
  SMD_RETURN_IF_ERROR(TorchCall("evaluator training", [&] {
    MovementDecoder decoder(e->config);
    decoder->to(e->device());
    {
      torch::optim::Adam opt(Parameters({e->movement.get(), decoder.get()}), torch::optim::AdamOptions(c.lr));
      for (int step = 0; step < c.autoencoder_steps; ++step) {
        const Batch batch = RandomBatch(train, c, *e, rng);
        torch::Tensor loss = MaskedSmoothL1(decoder->Decode(e->movement->Encode(batch.features)), batch.features,
                                            batch.lengths);
        opt.zero_grad();
        loss.backward();
        opt.step();
        report.reconstruction = loss.item<double>();
        bar.Add(1);
        bar.SetDetail(absl::StrFormat("autoencoder %.4f", report.reconstruction));
      }
    }
    e->movement->eval();
    for (torch::Tensor& p : e->movement->parameters()) p.set_requires_grad(false);
    torch::optim::Adam opt(Parameters({e->motion.get(), e->text.get(), e->classifier.get()}),
                           torch::optim::AdamOptions(c.lr));
    for (int step = 0; step < c.steps; ++step) {
      const Batch batch = RandomBatch(train, c, *e, rng);
      torch::Tensor codes;
      {
        torch::NoGradGuard no_grad;
        codes = e->movement->Encode(batch.features);
      }
      const torch::Tensor z = e->motion->Embed(codes, MovementLengths(batch.lengths));
      const torch::Tensor t = e->text->Embed(e->Tokens(batch.captions));
      torch::Tensor contrastive = ContrastiveLoss(z, t, c.temperature, batch.same);
      torch::Tensor action = torch::zeros({}, z.options());
      const torch::Tensor labelled = batch.actions >= 0;
      if (labelled.any().item<bool>()) {
        action = F::cross_entropy(e->classifier->Logits(z.index({labelled})), batch.actions.index({labelled}));
      }
      torch::Tensor loss = contrastive + c.action_weight * action;
      opt.zero_grad();
      loss.backward();
      opt.step();
      report.contrastive = contrastive.item<double>();
      report.action = action.item<double>();
      bar.Add(1);
      bar.SetDetail(absl::StrFormat("contrastive %.3f action %.3f", report.contrastive, report.action));
    }
    for (torch::Tensor& p : e->movement->parameters()) p.set_requires_grad(true);
    e->motion->eval();
    e->text->eval();
    e->classifier->eval();
    Evaluate(test, c.window, e, &report);
  }));
  bar.Finish();
  nlohmann::json training = {
      {"train_clips", train.size()}, {"test_clips", test.size()}, {"window", c.window}, {"batch", c.batch},
      {"autoencoder_steps", c.autoencoder_steps}, {"steps", c.steps}, {"lr", c.lr},
      {"temperature", c.temperature}, {"action_weight", c.action_weight}, {"seed", c.seed},
      {"reconstruction", report.reconstruction}, {"contrastive", report.contrastive}, {"action", report.action},
      {"test_top3", report.test_top3}, {"test_action_accuracy", report.test_action_accuracy}};
  e->training = training.dump(2);
  return report;
}

}  // namespace smd
