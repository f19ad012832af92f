#include "core/eval/evaluator_networks.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

namespace smd {
namespace {

EvaluatorConfig Small() {
  EvaluatorConfig c;
  c.feature_dim = 12;
  c.movement_width = 16;
  c.motion_hidden = 16;
  c.word_dim = 8;
  c.text_hidden = 16;
  c.embedding = 16;
  c.vocabulary_size = 20;
  c.num_actions = 3;
  return c;
}

TEST(EvaluatorNetworks, MovementCodesAreAQuarterOfTheFramesAndDecodeBack) {
  torch::manual_seed(1);
  const EvaluatorConfig c = Small();
  MovementEncoder encoder(c);
  MovementDecoder decoder(c);
  const torch::Tensor features = torch::randn({2, 16, c.feature_dim});
  const torch::Tensor codes = encoder->Encode(features);
  EXPECT_EQ(codes.sizes(), torch::IntArrayRef({2, 16 / kMovementStride, c.movement_width}));
  EXPECT_EQ(decoder->Decode(codes).sizes(), features.sizes());
  ActionClassifier classifier(c);
  EXPECT_EQ(classifier->Logits(torch::randn({5, c.embedding})).sizes(), torch::IntArrayRef({5, 3}));
}

TEST(EvaluatorNetworks, MotionEmbeddingsAreUnitAndIgnoreCodesPastTheirLength) {
  torch::manual_seed(2);
  const EvaluatorConfig c = Small();
  MotionEncoder motion(c);
  torch::Tensor codes = torch::randn({3, 6, c.movement_width});
  const torch::Tensor lengths = torch::tensor({2, 6, 4}, torch::kInt64);
  const torch::Tensor z = motion->Embed(codes, lengths);
  ASSERT_EQ(z.sizes(), torch::IntArrayRef({3, c.embedding}));
  EXPECT_TRUE(torch::allclose(z.norm(2, 1), torch::ones({3}), 1e-5, 1e-5));
  torch::Tensor changed = codes.clone();
  changed.index_put_({0, torch::indexing::Slice(2)}, 100.0);
  changed.index_put_({2, torch::indexing::Slice(4)}, -7.0);
  EXPECT_TRUE(torch::allclose(motion->Embed(changed, lengths), z, 1e-5, 1e-6));
  // Each row's embedding alone equals its embedding in the batch (rows are not mixed, and
  // the GRU's sorting by length is undone).
  const torch::Tensor alone = motion->Embed(codes.slice(0, 1, 2), lengths.slice(0, 1, 2));
  EXPECT_TRUE(torch::allclose(alone[0], z[1], 1e-5, 1e-6));
  // The codes matter within the length.
  changed = codes.clone();
  changed.index_put_({1, 0}, 5.0);
  EXPECT_GT((motion->Embed(changed, lengths)[1] - z[1]).abs().max().item<float>(), 1e-4);
}

TEST(EvaluatorNetworks, TextEmbeddingsIgnorePaddingAndReadAnEmptyText) {
  torch::manual_seed(3);
  const EvaluatorConfig c = Small();
  TextEncoder text(c);
  const torch::Tensor padded = text->Embed(torch::tensor({{5, 6, 7, 0, 0}, {0, 0, 0, 0, 0}}, torch::kInt64));
  const torch::Tensor tight = text->Embed(torch::tensor({{5, 6, 7}}, torch::kInt64));
  EXPECT_TRUE(torch::allclose(padded[0], tight[0], 1e-5, 1e-6));
  EXPECT_TRUE(torch::isfinite(padded).all().item<bool>());
  EXPECT_TRUE(torch::allclose(padded.norm(2, 1), torch::ones({2}), 1e-5, 1e-5));
  const torch::Tensor other = text->Embed(torch::tensor({{5, 7, 6}}, torch::kInt64));
  EXPECT_GT((other[0] - tight[0]).abs().max().item<float>(), 1e-4) << "word order matters";
}

TEST(ContrastiveLoss, IsLowForMatchedPairsAndIgnoresMarkedDuplicates) {
  torch::manual_seed(4);
  namespace F = torch::nn::functional;
  const torch::Tensor motion = F::normalize(torch::randn({8, 16}), F::NormalizeFuncOptions().dim(1));
  const torch::Tensor matched = ContrastiveLoss(motion, motion, 0.1);
  const torch::Tensor shuffled = ContrastiveLoss(motion, motion.roll(1, 0), 0.1);
  EXPECT_LT(matched.item<float>(), shuffled.item<float>());
  // Rows 0 and 1 the same pair twice: without the mask each is the other's hard negative.
  torch::Tensor twice = motion.clone();
  twice[1] = twice[0];
  torch::Tensor same = torch::eye(8, torch::kBool);
  same[0][1] = true;
  same[1][0] = true;
  EXPECT_LT(ContrastiveLoss(twice, twice, 0.1, same).item<float>(),
            ContrastiveLoss(twice, twice, 0.1).item<float>() - 0.1);
}

TEST(EvaluatorNetworks, LearnToMatchAFewPairs) {
  // Four motions and four texts, trained contrastively: the matched pairs end up nearest.
  torch::manual_seed(5);
  const EvaluatorConfig c = Small();
  MovementEncoder movement(c);
  MotionEncoder motion(c);
  TextEncoder text(c);
  const torch::Tensor features = torch::randn({4, 8, c.feature_dim});
  const torch::Tensor lengths = torch::full({4}, 2, torch::kInt64);
  const torch::Tensor tokens = torch::tensor({{2, 3, 0}, {4, 5, 6}, {7, 0, 0}, {8, 9, 0}}, torch::kInt64);
  std::vector<torch::Tensor> parameters;
  for (torch::nn::Module* m : std::vector<torch::nn::Module*>{movement.get(), motion.get(), text.get()}) {
    for (const torch::Tensor& p : m->parameters()) parameters.push_back(p);
  }
  torch::optim::Adam opt(parameters, torch::optim::AdamOptions(3e-3));
  float first = 0, last = 0;
  for (int step = 0; step < 150; ++step) {
    torch::Tensor loss = ContrastiveLoss(motion->Embed(movement->Encode(features), lengths), text->Embed(tokens), 0.1);
    if (step == 0) first = loss.item<float>();
    last = loss.item<float>();
    opt.zero_grad();
    loss.backward();
    opt.step();
  }
  EXPECT_LT(last, 0.25f * first);
  torch::NoGradGuard no_grad;
  const torch::Tensor distances = torch::cdist(motion->Embed(movement->Encode(features), lengths), text->Embed(tokens));
  EXPECT_TRUE(torch::equal(distances.argmin(1), torch::arange(4))) << distances;
}

}  // namespace
}  // namespace smd
