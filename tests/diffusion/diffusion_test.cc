#include <cmath>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/diffusion/guidance.h"
#include "core/diffusion/noise_schedule.h"
#include "core/diffusion/sampler.h"

namespace smd {
namespace {

TEST(NoiseSchedule, CosineIsMonotoneFromOneToZero) {
  NoiseSchedule s = *NoiseSchedule::Cosine(1000);
  EXPECT_EQ(s.num_steps(), 1000);
  EXPECT_EQ(s.alpha_bar(0), 1.0);
  EXPECT_GT(s.alpha_bar(1), 0.999);
  EXPECT_LT(s.alpha_bar(1000), 1e-3);
  for (int t = 1; t <= 1000; ++t) {
    ASSERT_LT(s.alpha_bar(t), s.alpha_bar(t - 1)) << t;
    ASSERT_GT(s.beta(t), 0) << t;
    ASSERT_LE(s.beta(t), NoiseSchedule::kMaxBeta + 1e-12) << t;
  }
}

TEST(NoiseSchedule, MatchesEquationSixAwayFromTheClip) {
  NoiseSchedule s = *NoiseSchedule::Cosine(1000);
  auto f = [](double t) {
    const double c = std::cos((t / 1000 + 0.008) / 1.008 * M_PI / 2);
    return c * c;
  };
  for (int t : {1, 100, 500, 900}) EXPECT_NEAR(s.alpha_bar(t), f(t) / f(0), 1e-9) << t;
}

TEST(NoiseSchedule, RejectsBadSizes) {
  EXPECT_FALSE(NoiseSchedule::Cosine(0).ok());
  EXPECT_FALSE(NoiseSchedule::Cosine(10, 0).ok());
}

TEST(NoiseSchedule, QSampleHasTheForwardMoments) {
  NoiseSchedule s = *NoiseSchedule::Cosine(1000);
  torch::manual_seed(0);
  const int64_t n = 200000;
  torch::Tensor x0 = torch::full({n, 1}, 2.0f);
  torch::Tensor t = torch::full({n}, 400, torch::kInt64);
  torch::Tensor x = s.QSample(x0, t, torch::randn({n, 1}));
  const double ab = s.alpha_bar(400);
  EXPECT_NEAR(x.mean().item<double>(), 2.0 * std::sqrt(ab), 0.01);
  EXPECT_NEAR(x.var().item<double>(), 1.0 - ab, 0.01);
}

TEST(SamplingPlan, RespacesEvenlyEndingAtT) {
  NoiseSchedule s = *NoiseSchedule::Cosine(1000);
  SamplingPlan full = *SamplingPlan::Create(s, {SamplerKind::kDdpm, 1000});
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(full.timestep(i), 1000 - i);
  SamplingPlan p = *SamplingPlan::Create(s, {SamplerKind::kDdim, 50});
  ASSERT_EQ(p.num_steps(), 50);
  EXPECT_EQ(p.timestep(0), 1000);
  EXPECT_EQ(p.timestep(49), 20);
  for (int i = 1; i < 50; ++i) EXPECT_LT(p.timestep(i), p.timestep(i - 1));
  EXPECT_FALSE(SamplingPlan::Create(s, {SamplerKind::kDdim, 0}).ok());
  EXPECT_FALSE(SamplingPlan::Create(s, {SamplerKind::kDdim, 1001}).ok());
}

TEST(SamplingPlan, PosteriorMatchesEquationsTenAndEleven) {
  NoiseSchedule s = *NoiseSchedule::Cosine(1000);
  SamplingPlan plan = *SamplingPlan::Create(s, {SamplerKind::kDdpm, 1000});
  torch::manual_seed(1);
  torch::Tensor x0 = torch::randn({5, 3}, torch::kFloat64), xt = torch::randn({5, 3}, torch::kFloat64);
  for (int t : {2, 10, 500, 1000}) {
    const int i = 1000 - t;
    const double ab = s.alpha_bar(t), ab_prev = s.alpha_bar(t - 1), beta = s.beta(t);
    torch::Tensor expected = std::sqrt(ab_prev) * beta / (1 - ab) * x0 +
                             std::sqrt(1 - beta) * (1 - ab_prev) / (1 - ab) * xt;
    EXPECT_TRUE(torch::allclose(plan.PosteriorMean(i, xt, x0), expected, 1e-9, 1e-9)) << t;
    EXPECT_NEAR(plan.PosteriorVariance(i), beta * (1 - ab_prev) / (1 - ab), 1e-12) << t;
  }
  EXPECT_NEAR(plan.PosteriorVariance(999), 0.0, 1e-12);  // t = 1: no noise is added
}

// With a perfect x0 predictor every sampler lands exactly on x0.
TEST(SampleLoop, PerfectPredictorRecoversX0) {
  NoiseSchedule s = *NoiseSchedule::Cosine(100);
  torch::manual_seed(2);
  torch::Tensor x0 = torch::randn({2, 4, 3}, torch::kFloat64);
  for (SamplerSpec spec : {SamplerSpec{SamplerKind::kDdpm, 100}, SamplerSpec{SamplerKind::kDdpm, 10},
                           SamplerSpec{SamplerKind::kDdim, 7}}) {
    SamplingPlan plan = *SamplingPlan::Create(s, spec);
    int calls = 0;
    absl::StatusOr<at::Tensor> out = SampleLoop(
        plan, torch::randn({2, 4, 3}, torch::kFloat64),
        [&](const at::Tensor&, int) -> absl::StatusOr<at::Tensor> { ++calls; return x0; },
        [] { return torch::randn({2, 4, 3}, torch::kFloat64); });
    ASSERT_TRUE(out.ok());
    EXPECT_EQ(calls, spec.steps);
    EXPECT_TRUE(torch::allclose(*out, x0, 1e-9, 1e-9)) << SamplerKindName(spec.kind) << spec.steps;
  }
}

TEST(SampleLoop, DdimIsDeterministicDdpmIsNot) {
  NoiseSchedule s = *NoiseSchedule::Cosine(50);
  auto denoise = [](const at::Tensor& x, int) -> absl::StatusOr<at::Tensor> { return 0.5 * x; };
  auto run = [&](SamplerKind kind, uint64_t noise_seed) {
    SamplingPlan plan = *SamplingPlan::Create(s, {kind, 10});
    torch::manual_seed(3);
    torch::Tensor start = torch::randn({8});
    torch::manual_seed(noise_seed);
    return *SampleLoop(plan, start, denoise, [] { return torch::randn({8}); });
  };
  EXPECT_TRUE(torch::equal(run(SamplerKind::kDdim, 1), run(SamplerKind::kDdim, 2)));
  EXPECT_FALSE(torch::equal(run(SamplerKind::kDdpm, 1), run(SamplerKind::kDdpm, 2)));
}

TEST(SamplerKind, Parses) {
  EXPECT_EQ(*ParseSamplerKind("ddpm"), SamplerKind::kDdpm);
  EXPECT_EQ(*ParseSamplerKind("ddim"), SamplerKind::kDdim);
  EXPECT_FALSE(ParseSamplerKind("euler").ok());
}

TEST(Guidance, RowsFollowEquationFifteen) {
  std::vector<GuidanceRow> none = GuidanceRows({0, 0});
  ASSERT_EQ(none.size(), 1u);
  EXPECT_FALSE(none[0].dynamic);
  EXPECT_FALSE(none[0].shape);
  EXPECT_EQ(none[0].weight, 1.0f);

  std::vector<GuidanceRow> dynamic_only = GuidanceRows({1, 0});
  ASSERT_EQ(dynamic_only.size(), 1u);
  EXPECT_TRUE(dynamic_only[0].dynamic);
  EXPECT_FALSE(dynamic_only[0].shape);

  std::vector<GuidanceRow> both = GuidanceRows({0.85f, 0.7f});
  ASSERT_EQ(both.size(), 3u);
  torch::Tensor preds = torch::tensor({1.0f, 10.0f, 100.0f}).view({3, 1});
  // u + s_d (d - u) + s_s (s - u)
  const float expected = 1 + 0.85f * (10 - 1) + 0.7f * (100 - 1);
  EXPECT_NEAR(CombineGuidance(both, preds).item<float>(), expected, 1e-4);
}

TEST(Guidance, ValidatesScales) {
  EXPECT_TRUE(ValidateGuidance({0.85f, 0.7f}).ok());
  EXPECT_FALSE(ValidateGuidance({-1, 0}).ok());
  EXPECT_FALSE(ValidateGuidance({0, std::nanf("")}).ok());
  EXPECT_FALSE(ValidateGuidance({11, 0}).ok());
}

}  // namespace
}  // namespace smd
