#include "core/eval/embedding_metrics.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace smd {
namespace {

Embeddings Gaussian(int rows, int cols, uint32_t seed, double sigma = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0, sigma);
  Embeddings x(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) x(i, j) = normal(rng);
  }
  return x;
}

TEST(FrechetDistance, IsZeroForTheSameSetAndMatchesClosedForms) {
  const Embeddings a = Gaussian(500, 8, 1);
  EXPECT_NEAR(*FrechetDistance(a, a), 0, 1e-8);
  // Shifted by d: the covariances agree, so FID = |d|^2.
  Embeddings shifted = a;
  shifted.rowwise() += Eigen::RowVectorXd::Constant(8, 0.5);
  EXPECT_NEAR(*FrechetDistance(a, shifted), 8 * 0.25, 1e-8);
  // Centred and scaled by 2: Σb = 4 Σa, FID = tr(Σa + 4 Σa - 4 Σa) = tr(Σa).
  const Embeddings centred = a.rowwise() - a.colwise().mean();
  const Eigen::MatrixXd cov = centred.transpose() * centred / 499.0;
  EXPECT_NEAR(*FrechetDistance(centred, 2 * centred), cov.trace(), 1e-8);
  EXPECT_NEAR(*FrechetDistance(centred, 2 * centred), *FrechetDistance(2 * centred, centred), 1e-8);
}

TEST(FrechetDistance, GrowsWithTheNoiseAddedToASet) {
  const Embeddings real = Gaussian(2000, 8, 2);
  EXPECT_LT(*FrechetDistance(real, Gaussian(2000, 8, 3)), 0.1) << "two draws of one distribution";
  double previous = 0;
  for (double sigma : {0.1, 0.3, 1.0, 3.0}) {
    const double fid = *FrechetDistance(real, real + Gaussian(2000, 8, 4, sigma));
    EXPECT_GT(fid, previous) << sigma;
    previous = fid;
  }
}

TEST(FrechetDistance, RefusesSetsItCannotFit) {
  EXPECT_FALSE(FrechetDistance(Gaussian(1, 4, 1), Gaussian(5, 4, 2)).ok());
  EXPECT_FALSE(FrechetDistance(Gaussian(5, 4, 1), Gaussian(5, 3, 2)).ok());
  Embeddings nan = Gaussian(5, 4, 1);
  nan(2, 2) = std::nan("");
  EXPECT_FALSE(FrechetDistance(nan, Gaussian(5, 4, 2)).ok());
}

TEST(RetrievalPrecision, IsOneForExactPairsAndChanceForUnrelatedOnes) {
  const Embeddings motion = Gaussian(3200, 16, 5);
  const RetrievalPrecision exact = *RetrievalPrecisionOf(motion, motion, 32, 1);
  EXPECT_EQ(exact.top[0], 1.0);
  EXPECT_EQ(exact.top[2], 1.0);
  const RetrievalPrecision chance = *RetrievalPrecisionOf(motion, Gaussian(3200, 16, 6), 32, 1);
  EXPECT_NEAR(chance.top[0], 1.0 / 32, 0.015);
  EXPECT_NEAR(chance.top[2], 3.0 / 32, 0.03);
  EXPECT_LE(chance.top[0], chance.top[1]);
  EXPECT_LE(chance.top[1], chance.top[2]);
  // Texts near their motions: far above chance, below exact.
  const RetrievalPrecision near = *RetrievalPrecisionOf(motion, motion + Gaussian(3200, 16, 7, 0.8), 32, 1);
  EXPECT_GT(near.top[2], 0.5);
  EXPECT_EQ(RetrievalPrecisionOf(motion, Gaussian(3200, 16, 6), 32, 1)->top, chance.top) << "same seed";
  EXPECT_FALSE(RetrievalPrecisionOf(motion.topRows(31), motion.topRows(31), 32, 1).ok());
  EXPECT_FALSE(RetrievalPrecisionOf(motion, motion.topRows(40), 32, 1).ok());
}

TEST(MatchingDistanceDiversityAndMultiModality, MeasureWhatTheySay) {
  const Embeddings motion = Gaussian(400, 16, 8);
  Embeddings text = motion;
  text.col(0).array() += 1.0;
  EXPECT_NEAR(*MatchingDistance(motion, text), 1.0, 1e-12);
  EXPECT_FALSE(MatchingDistance(motion, motion.topRows(3)).ok());

  // Independent N(0, I) rows in 16-D lie about sqrt(2 * 16) apart.
  EXPECT_NEAR(*Diversity(motion, 300, 1), std::sqrt(32.0), 0.1 * std::sqrt(32.0));
  EXPECT_EQ(*Diversity(Embeddings::Ones(400, 16), 300, 1), 0.0);
  EXPECT_FALSE(Diversity(motion.topRows(100), 300, 1).ok());

  std::vector<Embeddings> same(5, Embeddings::Ones(10, 16)), tight, loose;
  EXPECT_EQ(*MultiModality(same, 10, 1), 0.0);
  for (uint32_t t = 0; t < 5; ++t) {
    tight.push_back(Gaussian(10, 16, 20 + t, 0.1));
    loose.push_back(Gaussian(10, 16, 20 + t, 1.0));
  }
  EXPECT_LT(*MultiModality(tight, 10, 1), *MultiModality(loose, 10, 1));
  EXPECT_FALSE(MultiModality({Embeddings::Ones(1, 16)}, 10, 1).ok());
}

TEST(ConfidenceInterval, IsTheMeanAndNormalHalfWidth) {
  const Interval i = ConfidenceInterval({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(i.mean, 2.5);
  EXPECT_NEAR(i.half_width, 1.96 * std::sqrt(5.0 / 3.0) / 2.0, 1e-12);
  EXPECT_EQ(ConfidenceInterval({7}).half_width, 0.0);
}

}  // namespace
}  // namespace smd
