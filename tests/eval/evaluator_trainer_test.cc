#include "core/eval/evaluator_trainer.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/body/body_forward.h"
#include "core/body/procedural_body.h"
#include "core/eval/clip_features.h"
#include "core/motion/procedural_motion.h"

namespace smd {
namespace {

struct Data {
  FeatureSkeleton skeleton;
  std::vector<EvaluatorClip> clips;
  std::vector<std::string> actions = {"walk", "jump", "wave", "crawl"};
  TextVocabulary vocabulary;
};

// Procedural clips of four actions on random bodies, with the library's captions.
const Data& Shared() {
  static const Data* d = [] {
    auto* out = new Data;
    const BodyModel body = *BuildProceduralBody({.target_vertices = 2000});
    const BodyModelTensors tensors = *BodyModelTensors::Create(body, c10::Device(c10::kCPU));
    out->skeleton = *BodyFeatureSkeleton(body);
    std::vector<std::string> captions;
    for (int a = 0; a < static_cast<int>(out->actions.size()); ++a) {
      for (uint32_t seed = 0; seed < 4; ++seed) {
        const Eigen::VectorXf shape = RandomShape(body, 100 + seed);
        ProceduralClipSpec spec = SampleProceduralSpec(
            *ParseAction(out->actions[a]), std::vector<float>(shape.data(), shape.data() + shape.size()), seed);
        spec.num_frames = 40;
        const MotionClip clip = *GenerateProceduralClip(body, spec);
        out->clips.push_back({clip.id, a, clip.captions, *ClipFeatures(body, tensors, clip, out->skeleton)});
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

}  // namespace
}  // namespace smd
