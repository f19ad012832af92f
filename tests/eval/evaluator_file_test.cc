#include "core/eval/evaluator_file.h"

#include <filesystem>
#include <functional>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/util/array_file.h"

namespace smd {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / name).string();
}

FeatureSkeleton SomeSkeleton() {
  FeatureRows rest(kFeatureJoints, 3);
  for (int j = 0; j < kFeatureJoints; ++j) rest.row(j) << 0.01f * j, 0.1f * j, 0.02f;
  return *MakeFeatureSkeleton(FeatureSkeletonParents(), rest);
}

EvaluatorConfig SmallConfig(const TextVocabulary& vocabulary) {
  EvaluatorConfig c;
  c.movement_width = 16;
  c.motion_hidden = 16;
  c.word_dim = 8;
  c.text_hidden = 16;
  c.embedding = 16;
  c.max_words = 8;
  c.vocabulary_size = static_cast<int>(vocabulary.size());
  c.num_actions = 2;
  return c;
}

MotionEvaluator SmallEvaluator() {
  torch::manual_seed(1);
  TextVocabulary vocabulary = TextVocabulary::Build({"a person walks forward", "a person runs in a circle"});
  const EvaluatorConfig c = SmallConfig(vocabulary);
  absl::StatusOr<MotionEvaluator> e =
      NewMotionEvaluator(c, vocabulary, {"walk", "run"}, SomeSkeleton(), c10::Device(c10::kCPU));
  EXPECT_TRUE(e.ok()) << e.status();
  e->feature_mean = torch::randn({c.feature_dim});
  e->feature_std = torch::rand({c.feature_dim}) + 0.5;
  e->training = R"({"steps": 10})";
  return *std::move(e);
}

TEST(MotionEvaluatorFile, SavesAndLoadsToTheSameEmbeddings) {
  MotionEvaluator e = SmallEvaluator();
  const std::string path = TempPath("small.smdeval");
  ASSERT_TRUE(SaveMotionEvaluator(e, path).ok());
  absl::StatusOr<MotionEvaluator> back = LoadMotionEvaluator(path, c10::Device(c10::kCPU));
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->action_names, e.action_names);
  EXPECT_EQ(back->vocabulary.words(), e.vocabulary.words());
  EXPECT_EQ(back->skeleton.rest, e.skeleton.rest);
  EXPECT_NE(back->training.find("\"steps\": 10"), std::string::npos) << back->training;
  e.movement->eval();
  e.motion->eval();
  e.text->eval();
  const torch::Tensor features = torch::randn({3, 16, kMotionFeatureWidth});
  const torch::Tensor lengths = torch::tensor({16, 8, 12}, torch::kInt64);
  EXPECT_TRUE(torch::equal(back->EmbedMotions(features, lengths), e.EmbedMotions(features, lengths)));
  const std::vector<std::string> texts = {"a person walks forward", "someone runs", ""};
  const torch::Tensor z = back->EmbedTexts(texts);
  EXPECT_TRUE(torch::equal(z, e.EmbedTexts(texts)));
  EXPECT_EQ(z.sizes(), torch::IntArrayRef({3, 16}));
  // Normalisation is part of the evaluator: other statistics, other embeddings.
  back->feature_mean += 1;
  EXPECT_FALSE(torch::allclose(back->EmbedMotions(features, lengths), e.EmbedMotions(features, lengths)));
}

TEST(MotionEvaluatorFile, RefusesPiecesThatDoNotFitTogether) {
  TextVocabulary vocabulary = TextVocabulary::Build({"a person walks"});
  EvaluatorConfig c = SmallConfig(vocabulary);
  EXPECT_FALSE(NewMotionEvaluator(c, vocabulary, {"walk"}, SomeSkeleton(), c10::Device(c10::kCPU)).ok())
      << "two actions in the config, one name";
  c.vocabulary_size += 1;
  EXPECT_FALSE(NewMotionEvaluator(c, vocabulary, {"walk", "run"}, SomeSkeleton(), c10::Device(c10::kCPU)).ok());

  MotionEvaluator e = SmallEvaluator();
  const std::string path = TempPath("refused.smdeval");
  ASSERT_TRUE(SaveMotionEvaluator(e, path).ok());
  const NpzArrays saved = *ReadArrayFile(path, kEvaluatorMagic, kEvaluatorVersion);
  auto refused = [&](const std::function<void(NpzArrays&)>& change, const std::string& expected) {
    NpzArrays arrays = saved;
    change(arrays);
    ASSERT_TRUE(WriteArrayFile(path, kEvaluatorMagic, kEvaluatorVersion, arrays).ok());
    absl::Status s = LoadMotionEvaluator(path, c10::Device(c10::kCPU)).status();
    EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss) << s;
    EXPECT_NE(s.message().find(expected), std::string::npos) << s;
    EXPECT_NE(s.message().find(path), std::string::npos) << s;
  };
  refused([](NpzArrays& a) { a["feature_std"].data.assign(a["feature_std"].data.size(), '\0'); }, "std is not positive");
  refused([](NpzArrays& a) { a.erase("text/words.weight"); }, "\"text/words.weight\" are missing");
  refused([](NpzArrays& a) { a["skeleton_rest"].shape = {11, 6}; }, "rest joints");
  refused([](NpzArrays& a) { a["meta"] = MakeStringArray(R"({"config": {"feature_dim": 12}})"); }, "feature_dim");
  refused([](NpzArrays& a) { a["meta"] = MakeStringArray("[1, 2]"); }, "not a JSON object");

  ASSERT_TRUE(WriteArrayFile(path, kEvaluatorMagic, kEvaluatorVersion + 1, saved).ok());
  EXPECT_EQ(LoadMotionEvaluator(path, c10::Device(c10::kCPU)).status().code(), absl::StatusCode::kFailedPrecondition);
  ASSERT_TRUE(WriteArrayFile(path, "SMDMODEL", kEvaluatorVersion, saved).ok());
  EXPECT_EQ(LoadMotionEvaluator(path, c10::Device(c10::kCPU)).status().code(), absl::StatusCode::kDataLoss);
}

}  // namespace
}  // namespace smd
