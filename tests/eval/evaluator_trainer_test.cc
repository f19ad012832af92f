#include "core/eval/evaluator_trainer.h"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <random>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/body/body_forward.h"
#include "core/eval/clip_features.h"
#include "core/eval/embedding_metrics.h"
#include "core/motion/procedural_motion.h"
#include "tests/testing/procedural_bodies.h"

namespace smd {
namespace {

struct Data {
  FeatureSkeleton skeleton;
  std::vector<int> parents;
  std::vector<EvaluatorClip> clips;
  std::vector<FeatureRows> joints;  // clips[i]'s joints [F, 3J] at 20 fps
  std::vector<std::string> actions = {"walk", "jump", "wave", "crawl"};
  TextVocabulary vocabulary;
};

// Procedural clips of four actions on random bodies, with the library's captions.
const Data& Shared() {
  static const Data* d = [] {
    auto* out = new Data;
    const BodyModel& body = testing::SharedProceduralBody(2000);
    const BodyModelTensors tensors = *BodyModelTensors::Create(body, c10::Device(c10::kCPU));
    out->skeleton = *BodyFeatureSkeleton(body);
    out->parents = body.parents;
    std::vector<std::string> captions;
    for (int a = 0; a < static_cast<int>(out->actions.size()); ++a) {
      for (uint32_t seed = 0; seed < 4; ++seed) {
        const Eigen::VectorXf shape = RandomShape(body, 100 + seed);
        ProceduralClipSpec spec = SampleProceduralSpec(
            *ParseAction(out->actions[a]), std::vector<float>(shape.data(), shape.data() + shape.size()), seed);
        spec.num_frames = 40;
        const MotionClip clip = *GenerateProceduralClip(body, spec);
        out->clips.push_back({clip.id, a, clip.captions, *ClipFeatures(body, tensors, clip, out->skeleton)});
        out->joints.push_back(*ClipJointPositions(body, tensors, clip));
        captions.insert(captions.end(), clip.captions.begin(), clip.captions.end());
      }
    }
    out->vocabulary = TextVocabulary::Build(captions);
    return out;
  }();
  return *d;
}

MotionEvaluator Untrained() {
  const Data& d = Shared();
  EvaluatorConfig c;
  c.movement_width = 32;
  c.motion_hidden = 32;
  c.word_dim = 16;
  c.text_hidden = 32;
  c.embedding = 32;
  c.max_words = 16;
  c.vocabulary_size = static_cast<int>(d.vocabulary.size());
  c.num_actions = static_cast<int>(d.actions.size());
  torch::manual_seed(1);  // the initial weights
  return *NewMotionEvaluator(c, d.vocabulary, d.actions, d.skeleton, c10::Device(c10::kCPU));
}

EvaluatorTrainConfig Short(int autoencoder_steps, int steps) {
  EvaluatorTrainConfig c;
  c.window = 32;
  c.batch = 8;
  c.autoencoder_steps = autoencoder_steps;
  c.steps = steps;
  c.lr = 2e-3;
  return c;
}

TEST(TrainMotionEvaluator, LearnsTheActionsAndReconstructsMovementsRepeatably) {
  const Data& d = Shared();
  MotionEvaluator first = Untrained();
  absl::StatusOr<EvaluatorTrainReport> one = TrainMotionEvaluator(d.clips, d.clips, Short(1, 0), &first, false);
  ASSERT_TRUE(one.ok()) << one.status();

  MotionEvaluator e = Untrained();
  absl::StatusOr<EvaluatorTrainReport> r = TrainMotionEvaluator(d.clips, d.clips, Short(80, 200), &e, false);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_LT(r->reconstruction, 0.5 * one->reconstruction);
  EXPECT_GT(r->test_action_accuracy, 0.7) << "4 actions: chance is 0.25";
  EXPECT_NE(e.training.find("\"steps\": 200"), std::string::npos) << e.training;
  EXPECT_TRUE(torch::isfinite(e.feature_std).all().item<bool>());
  EXPECT_GT(e.feature_std.min().item<float>(), 0);

  MotionEvaluator again = Untrained();
  ASSERT_TRUE(TrainMotionEvaluator(d.clips, d.clips, Short(80, 200), &again, false).ok());
  const std::vector<std::string> texts = {d.clips[0].captions[0], d.clips[5].captions[0]};
  EXPECT_TRUE(torch::equal(again.EmbedTexts(texts), e.EmbedTexts(texts))) << "same clips and config";
}

TEST(TrainMotionEvaluator, RefusesBadConfigsAndClips) {
  const Data& d = Shared();
  MotionEvaluator e = Untrained();
  EvaluatorTrainConfig c = Short(1, 1);
  c.window = 30;
  EXPECT_EQ(TrainMotionEvaluator(d.clips, {}, c, &e, false).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(TrainMotionEvaluator({d.clips[0]}, {}, Short(1, 1), &e, false).ok());
  std::vector<EvaluatorClip> bad = d.clips;
  bad[3].captions.clear();
  absl::Status s = TrainMotionEvaluator(bad, {}, Short(1, 1), &e, false).status();
  EXPECT_NE(s.message().find(bad[3].id), std::string::npos) << s;
  bad = d.clips;
  bad[2].action = 9;
  EXPECT_FALSE(TrainMotionEvaluator(bad, {}, Short(1, 1), &e, false).ok());
}

// The evaluator's embeddings [clips, E] of each motion's first 32 frames.
Embeddings Embed(MotionEvaluator& e, const std::vector<FeatureRows>& features) {
  const int64_t B = static_cast<int64_t>(features.size());
  torch::Tensor x = torch::zeros({B, 32, kMotionFeatureWidth});
  std::vector<int64_t> lengths;
  for (int64_t b = 0; b < B; ++b) {
    const int T = std::min<int>(32, static_cast<int>(features[b].rows())) / 4 * 4;
    std::memcpy(x[b].data_ptr<float>(), features[b].data(), sizeof(float) * T * kMotionFeatureWidth);
    lengths.push_back(T);
  }
  return ToEmbeddings(e.EmbedMotions(x, torch::tensor(lengths)));
}

// The sanity properties of issue 20 on a small trained evaluator: FID of real against itself
// is 0 and grows with the noise added to the real joints (1, 3, 10, 30 cm), and time-shuffled
// motion scores away from real. (Measured: 0.51, 1.21, 1.47, 1.63; shuffled 0.29.)
TEST(TrainedEvaluator, FidGrowsWithJointNoiseAndTimeShuffling) {
  const Data& d = Shared();
  MotionEvaluator e = Untrained();
  ASSERT_TRUE(TrainMotionEvaluator(d.clips, {}, Short(80, 200), &e, false).ok());
  std::vector<FeatureRows> real;
  for (const EvaluatorClip& c : d.clips) real.push_back(c.features);
  const Embeddings reference = Embed(e, real);
  EXPECT_NEAR(*FrechetDistance(reference, Embed(e, real)), 0, 1e-6);
  std::mt19937 rng(3);
  double previous = 0;
  for (double sigma : {0.01, 0.03, 0.10, 0.30}) {
    std::normal_distribution<float> noise(0, static_cast<float>(sigma));
    std::vector<FeatureRows> noisy;
    for (const FeatureRows& j : d.joints) {
      FeatureRows n = j.unaryExpr([&](float v) { return v + noise(rng); });
      noisy.push_back(*MotionFeatures(n, 20, d.parents, d.skeleton, "noisy"));
    }
    const double fid = *FrechetDistance(reference, Embed(e, noisy));
    EXPECT_GT(fid, previous) << sigma << " m of noise";
    previous = fid;
  }
  std::vector<FeatureRows> shuffled;
  for (const FeatureRows& j : d.joints) {
    std::vector<int> order(j.rows());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    FeatureRows s(j.rows(), j.cols());
    for (int f = 0; f < j.rows(); ++f) s.row(f) = j.row(order[f]);
    shuffled.push_back(*MotionFeatures(s, 20, d.parents, d.skeleton, "shuffled"));
  }
  const double fid_shuffled = *FrechetDistance(reference, Embed(e, shuffled));
  EXPECT_GT(fid_shuffled, 0.1) << "time-shuffled motion";
}

}  // namespace
}  // namespace smd
