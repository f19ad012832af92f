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
  EXPECT_FALSE(NoiseSchedule::Cosine(10, -2).ok());
  EXPECT_FALSE(NoiseSchedule::Cosine(10, std::nan("")).ok());
  EXPECT_FALSE(NoiseSchedule::Cosine(10, INFINITY).ok());
  EXPECT_FALSE(NoiseSchedule::Cosine(10, 1e-300).ok());  // every alpha_bar would be 1
  EXPECT_FALSE(NoiseSchedule::Cosine(10, 65).ok());
  EXPECT_TRUE(NoiseSchedule::Cosine(10, NoiseSchedule::kMaxShift).ok());
}

// The shift divides every t's signal-to-noise ratio by shift^2 (away from the clip at T),
// keeps the schedule monotone within (0, 1], and shift 1 is the plain schedule bit for bit.
TEST(NoiseSchedule, ShiftDividesTheSignalToNoiseRatio) {
  const NoiseSchedule plain = *NoiseSchedule::Cosine(1000);
  const NoiseSchedule one = *NoiseSchedule::Cosine(1000, 1.0);
  const NoiseSchedule shifted = *NoiseSchedule::Cosine(1000, 3.0);
  auto snr = [](const NoiseSchedule& s, int t) { return s.alpha_bar(t) / (1 - s.alpha_bar(t)); };
  for (int t = 0; t <= 1000; ++t) ASSERT_EQ(one.alpha_bar(t), plain.alpha_bar(t)) << t;
  for (int t : {1, 100, 500, 800, 950}) {
    EXPECT_NEAR(snr(shifted, t) / snr(plain, t), 1.0 / 9.0, 1e-9) << t;
  }
  EXPECT_EQ(shifted.alpha_bar(0), 1.0);
  for (int t = 1; t <= 1000; ++t) {
    ASSERT_LT(shifted.alpha_bar(t), shifted.alpha_bar(t - 1)) << t;
    ASSERT_LE(shifted.beta(t), NoiseSchedule::kMaxBeta + 1e-12) << t;
  }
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

// alpha_bar(t) of the cosine schedule (Nichol & Dhariwal, s = 0.008), written out here
// rather than taken from NoiseSchedule: exact wherever no beta was clipped before t, which
// holds away from t = T.
double CosineAlphaBar(int t, int T) {
  auto f = [&](double u) {
    const double c = std::cos((u / T + 0.008) / 1.008 * M_PI / 2);
    return c * c;
  };
  return f(t) / f(0);
}

// Respaced DDPM, K = 10 of T = 1000, at step 3 (t = 700 -> 600): the update is the
// posterior q(x_600 | x_700, x0) of the respaced chain plus its standard deviation times
// the noise.
TEST(SamplingPlan, RespacedDdpmAtAnIntermediateStepIsTheClosedFormPosterior) {
  const int T = 1000, K = 10, i = 3;
  SamplingPlan plan = *SamplingPlan::Create(*NoiseSchedule::Cosine(T), {SamplerKind::kDdpm, K});
  ASSERT_EQ(plan.timestep(i), 700);
  ASSERT_EQ(plan.timestep(i + 1), 600);
  ASSERT_TRUE(plan.NeedsNoise(i));
  const double ab = CosineAlphaBar(700, T), ab_prev = CosineAlphaBar(600, T);
  const double alpha = ab / ab_prev, beta = 1 - alpha;  // the respaced step's beta
  torch::manual_seed(11);
  const torch::Tensor x0 = torch::randn({6, 3}, torch::kFloat64), xt = torch::randn({6, 3}, torch::kFloat64);
  const torch::Tensor noise = torch::randn({6, 3}, torch::kFloat64);
  const torch::Tensor mean =
      std::sqrt(ab_prev) * beta / (1 - ab) * x0 + std::sqrt(alpha) * (1 - ab_prev) / (1 - ab) * xt;
  const double variance = beta * (1 - ab_prev) / (1 - ab);
  EXPECT_TRUE(torch::allclose(plan.Step(i, xt, x0, noise), mean + std::sqrt(variance) * noise, 1e-9, 1e-9));
  EXPECT_NEAR(plan.PosteriorVariance(i), variance, 1e-12);
  // The noise enters with exactly that standard deviation.
  const torch::Tensor without = plan.Step(i, xt, x0, torch::zeros_like(noise));
  EXPECT_TRUE(torch::allclose(plan.Step(i, xt, x0, noise) - without, std::sqrt(variance) * noise, 1e-9, 1e-9));
}

// DDIM (eta = 0), K = 20 of T = 1000, at step 5 (t = 750 -> 700): x_prev = sqrt(ab_prev) x0
// + sqrt(1 - ab_prev) eps with eps = (x_t - sqrt(ab) x0) / sqrt(1 - ab); noise is ignored.
TEST(SamplingPlan, DdimAtAnIntermediateStepIsTheClosedFormUpdate) {
  const int T = 1000, K = 20, i = 5;
  SamplingPlan plan = *SamplingPlan::Create(*NoiseSchedule::Cosine(T), {SamplerKind::kDdim, K});
  ASSERT_EQ(plan.timestep(i), 750);
  ASSERT_EQ(plan.timestep(i + 1), 700);
  const double ab = CosineAlphaBar(750, T), ab_prev = CosineAlphaBar(700, T);
  torch::manual_seed(12);
  const torch::Tensor x0 = torch::randn({6, 3}, torch::kFloat64), xt = torch::randn({6, 3}, torch::kFloat64);
  const torch::Tensor eps = (xt - std::sqrt(ab) * x0) / std::sqrt(1 - ab);
  const torch::Tensor expected = std::sqrt(ab_prev) * x0 + std::sqrt(1 - ab_prev) * eps;
  EXPECT_TRUE(torch::allclose(plan.Step(i, xt, x0, torch::Tensor()), expected, 1e-9, 1e-9));
  EXPECT_TRUE(torch::allclose(plan.Step(i, xt, x0, torch::randn({6, 3}, torch::kFloat64)), expected, 1e-9, 1e-9))
      << "DDIM used the noise it was given";
}

// A DDIM run asks for no noise at all: a noise source that fails the test and returns NaN
// would show in the count and in the result. DDPM asks once per step but the last.
TEST(SampleLoop, DdimNeverDrawsNoise) {
  NoiseSchedule s = *NoiseSchedule::Cosine(1000);
  auto denoise = [](const at::Tensor& x, int) -> absl::StatusOr<at::Tensor> { return 0.5 * x; };
  for (SamplerSpec spec : {SamplerSpec{SamplerKind::kDdim, 1}, SamplerSpec{SamplerKind::kDdim, 37},
                           SamplerSpec{SamplerKind::kDdim, 1000}}) {
    SamplingPlan plan = *SamplingPlan::Create(s, spec);
    int draws = 0;
    absl::StatusOr<at::Tensor> out = SampleLoop(plan, torch::randn({8}, torch::kFloat64), denoise, [&] {
      ++draws;
      ADD_FAILURE() << "DDIM-" << spec.steps << " drew noise";
      return torch::full({8}, std::nan(""), torch::kFloat64);
    });
    ASSERT_TRUE(out.ok());
    EXPECT_EQ(draws, 0);
    EXPECT_TRUE(torch::isfinite(*out).all().item<bool>());
    for (int i = 0; i < plan.num_steps(); ++i) EXPECT_FALSE(plan.NeedsNoise(i));
  }
  SamplingPlan ddpm = *SamplingPlan::Create(s, {SamplerKind::kDdpm, 25});
  int draws = 0;
  ASSERT_TRUE(SampleLoop(ddpm, torch::randn({8}, torch::kFloat64), denoise, [&] {
                ++draws;
                return torch::randn({8}, torch::kFloat64);
              }).ok());
  EXPECT_EQ(draws, 24);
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
