// The shipped evaluator (models/smd-evaluator.smdeval) on the procedural library's test
// split, which it never trained on (issue 20, deliverable 4): real motion retrieves its own
// captions far above chance and shuffled pairs do not, its classifier recognises real
// motion's actions, and the test split lies closer to the train split than to itself
// played backwards.
#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/body/body_forward.h"
#include "core/eval/embedding_metrics.h"
#include "core/eval/eval_clips.h"
#include "core/eval/evaluator_file.h"
#include "tests/testing/procedural_bodies.h"

namespace smd {
namespace {

class ShippedEvaluator : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    absl::StatusOr<MotionEvaluator> e =
        LoadMotionEvaluator(std::string(SMD_SOURCE_DIR) + "/models/smd-evaluator.smdeval", c10::Device(c10::kCPU));
    ASSERT_TRUE(e.ok()) << e.status();
    evaluator_ = new MotionEvaluator(*std::move(e));
    const BodyModel* body = &testing::SharedProceduralBody();
    absl::StatusOr<BodyModelTensors> tensors = BodyModelTensors::Create(*body, c10::Device(c10::kCPU));
    ASSERT_TRUE(tensors.ok()) << tensors.status();
    const EvalClipOptions options{.subjects = 100, .max_clips = 64};
    for (auto [split, out] : {std::pair{Split::kTest, &test_}, std::pair{Split::kTrain, &train_}}) {
      absl::StatusOr<std::vector<EvalClip>> clips =
          ProceduralEvalClips(*body, *tensors, evaluator_->skeleton, split, options);
      ASSERT_TRUE(clips.ok()) << clips.status();
      *out = new std::vector<EvalClip>(*std::move(clips));
    }
  }
  static void TearDownTestSuite() {
    delete evaluator_;
    delete test_;
    delete train_;
  }
  static Embeddings Embed(const std::vector<EvalClip>& clips, bool reversed = false) {
    std::vector<FeatureRows> f;
    for (const EvalClip& c : clips) {
      if (!reversed) {
        f.push_back(c.features);
        continue;
      }
      // The joints played backwards, through the same features.
      FeatureRows joints = c.joints.colwise().reverse();
      absl::StatusOr<FeatureRows> r =
          MotionFeatures(joints, c.fps, testing::SharedProceduralBody().parents, evaluator_->skeleton, c.id);
      EXPECT_TRUE(r.ok()) << r.status();
      if (r.ok()) f.push_back(*r);
    }
    return ToEmbeddings(evaluator_->EmbedFeatureRows(f));
  }
  static std::vector<std::string> Captions(const std::vector<EvalClip>& clips) {
    std::vector<std::string> out;
    for (const EvalClip& c : clips) out.push_back(c.captions[0]);
    return out;
  }
  static MotionEvaluator* evaluator_;
  static std::vector<EvalClip>* test_;
  static std::vector<EvalClip>* train_;
};
MotionEvaluator* ShippedEvaluator::evaluator_ = nullptr;
std::vector<EvalClip>* ShippedEvaluator::test_ = nullptr;
std::vector<EvalClip>* ShippedEvaluator::train_ = nullptr;

TEST_F(ShippedEvaluator, RealPairsRetrieveTheirCaptionsAndShuffledPairsDoNot) {
  ASSERT_GE(test_->size(), 64u);
  const Embeddings motions = Embed(*test_);
  std::vector<std::string> captions = Captions(*test_);
  const Embeddings texts = ToEmbeddings(evaluator_->EmbedTexts(captions));
  absl::StatusOr<RetrievalPrecision> real = RetrievalPrecisionOf(motions, texts, 32, 1);
  ASSERT_TRUE(real.ok()) << real.status();
  std::printf("real pairs: top-1 %.3f top-2 %.3f top-3 %.3f (chance 0.031 / 0.063 / 0.094)\n", real->top[0],
              real->top[1], real->top[2]);
  EXPECT_GT(real->top[2], 0.5);
  // Shuffled: each motion paired with another clip's caption. A caption of the same action
  // still fits the motion, and about a tenth of the shuffled pairs are of one action, so
  // chance here sits a little above 3/32.
  std::mt19937 rng(7);
  std::shuffle(captions.begin(), captions.end(), rng);
  absl::StatusOr<RetrievalPrecision> shuffled =
      RetrievalPrecisionOf(motions, ToEmbeddings(evaluator_->EmbedTexts(captions)), 32, 1);
  ASSERT_TRUE(shuffled.ok()) << shuffled.status();
  std::printf("shuffled pairs: top-3 %.3f\n", shuffled->top[2]);
  EXPECT_LT(shuffled->top[2], 0.3);
}

TEST_F(ShippedEvaluator, RecognisesTheActionsOfRealTestClips) {
  const torch::Tensor predicted = evaluator_->Classify(evaluator_->EmbedFeatureRows([&] {
    std::vector<FeatureRows> f;
    for (const EvalClip& c : *test_) f.push_back(c.features);
    return f;
  }()));
  int correct = 0, labelled = 0;
  for (size_t i = 0; i < test_->size(); ++i) {
    const auto& names = evaluator_->action_names;
    auto it = std::find(names.begin(), names.end(), (*test_)[i].action);
    if (it == names.end()) continue;
    ++labelled;
    correct += predicted[static_cast<int64_t>(i)].item<int64_t>() == it - names.begin();
  }
  ASSERT_GT(labelled, 32);
  std::printf("action accuracy on %d real test clips: %.3f\n", labelled, static_cast<double>(correct) / labelled);
  EXPECT_GT(static_cast<double>(correct) / labelled, 0.9);
}

TEST_F(ShippedEvaluator, TestSplitIsCloserToTrainThanToItselfBackwards) {
  const Embeddings test = Embed(*test_), train = Embed(*train_), backwards = Embed(*test_, true);
  absl::StatusOr<double> real = FrechetDistance(test, train);
  absl::StatusOr<double> reversed = FrechetDistance(backwards, train);
  ASSERT_TRUE(real.ok() && reversed.ok());
  std::printf("FID test vs train %.3f, backwards test vs train %.3f\n", *real, *reversed);
  EXPECT_LT(*real, *reversed);
}

}  // namespace
}  // namespace smd
