#include "core/eval/embedding_metrics.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include <Eigen/Eigenvalues>

#include "absl/strings/str_cat.h"

namespace smd {
namespace {

// Draws from std::mt19937, whose output the standard fixes, reduced by modulo: the same on
// every platform (std::uniform_int_distribution is not).
size_t Draw(std::mt19937& rng, size_t n) { return static_cast<size_t>(rng()) % n; }

std::vector<int> Permutation(int n, std::mt19937& rng) {
  std::vector<int> p(n);
  std::iota(p.begin(), p.end(), 0);
  for (int i = n - 1; i > 0; --i) std::swap(p[i], p[Draw(rng, i + 1)]);
  return p;
}

// `count` indices in [0, n): without replacement when count <= n, with otherwise.
std::vector<int> Choose(int n, int count, std::mt19937& rng) {
  if (count <= n) {
    std::vector<int> p = Permutation(n, rng);
    p.resize(count);
    return p;
  }
  std::vector<int> out(count);
  for (int& i : out) i = static_cast<int>(Draw(rng, n));
  return out;
}

absl::Status CheckPaired(const Embeddings& a, const Embeddings& b, const char* what) {
  if (a.rows() != b.rows() || a.cols() != b.cols() || a.rows() == 0) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": the motion and text embeddings are [", a.rows(), ", ",
                                                   a.cols(), "] and [", b.rows(), ", ", b.cols(),
                                                   "]; they must be the same, non-empty size"));
  }
  return absl::OkStatus();
}

Eigen::MatrixXd Covariance(const Embeddings& x, const Eigen::RowVectorXd& mean) {
  const Eigen::MatrixXd centred = x.rowwise() - mean;
  return centred.transpose() * centred / static_cast<double>(x.rows() - 1);
}

// The square root of a symmetric positive semi-definite matrix.
Eigen::MatrixXd SqrtPsd(const Eigen::MatrixXd& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m);
  const Eigen::VectorXd roots = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return eig.eigenvectors() * roots.asDiagonal() * eig.eigenvectors().transpose();
}

double MeanPairDistance(const Embeddings& x, int pairs, std::mt19937& rng) {
  const std::vector<int> first = Choose(static_cast<int>(x.rows()), pairs, rng);
  const std::vector<int> second = Choose(static_cast<int>(x.rows()), pairs, rng);
  double sum = 0;
  for (int i = 0; i < pairs; ++i) sum += (x.row(first[i]) - x.row(second[i])).norm();
  return sum / pairs;
}

}  // namespace

absl::StatusOr<double> FrechetDistance(const Embeddings& a, const Embeddings& b) {
  if (a.rows() < 2 || b.rows() < 2 || a.cols() != b.cols()) {
    return absl::InvalidArgumentError(absl::StrCat("FID: the sets are [", a.rows(), ", ", a.cols(), "] and [",
                                                   b.rows(), ", ", b.cols(),
                                                   "]; each needs 2 rows at least, of the same width"));
  }
  if (!a.allFinite() || !b.allFinite()) return absl::InvalidArgumentError("FID: an embedding is not finite");
  const Eigen::RowVectorXd mean_a = a.colwise().mean(), mean_b = b.colwise().mean();
  const Eigen::MatrixXd cov_a = Covariance(a, mean_a), cov_b = Covariance(b, mean_b);
  const Eigen::MatrixXd root_a = SqrtPsd(cov_a);
  const Eigen::MatrixXd middle = root_a * cov_b * root_a;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (middle + middle.transpose()), Eigen::EigenvaluesOnly);
  const double cross = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().sum();
  return (mean_a - mean_b).squaredNorm() + cov_a.trace() + cov_b.trace() - 2 * cross;
}

absl::StatusOr<RetrievalPrecision> RetrievalPrecisionOf(const Embeddings& motion, const Embeddings& text,
                                                        int batch, uint32_t seed) {
  if (absl::Status s = CheckPaired(motion, text, "R-precision"); !s.ok()) return s;
  if (batch < 3 || motion.rows() < batch) {
    return absl::InvalidArgumentError(absl::StrCat("R-precision: batches of ", batch, " from ", motion.rows(),
                                                   " pairs; a batch needs 3 pairs at least and no more than there are"));
  }
  std::mt19937 rng(seed);
  const std::vector<int> order = Permutation(static_cast<int>(motion.rows()), rng);
  const int batches = static_cast<int>(motion.rows()) / batch;
  std::array<int64_t, 3> hits{};
  for (int b = 0; b < batches; ++b) {
    for (int i = 0; i < batch; ++i) {
      const int m = order[b * batch + i];
      const double own = (motion.row(m) - text.row(m)).norm();
      // The own text's rank: how many texts of the batch are strictly nearer.
      int nearer = 0;
      for (int j = 0; j < batch; ++j) {
        if (j != i && (motion.row(m) - text.row(order[b * batch + j])).norm() < own) ++nearer;
      }
      for (int k = 0; k < 3; ++k) hits[k] += nearer <= k ? 1 : 0;
    }
  }
  RetrievalPrecision r;
  for (int k = 0; k < 3; ++k) r.top[k] = static_cast<double>(hits[k]) / (batches * batch);
  return r;
}

absl::StatusOr<double> MatchingDistance(const Embeddings& motion, const Embeddings& text) {
  if (absl::Status s = CheckPaired(motion, text, "MM-Dist"); !s.ok()) return s;
  return (motion - text).rowwise().norm().mean();
}

absl::StatusOr<double> Diversity(const Embeddings& motions, int pairs, uint32_t seed) {
  if (pairs < 1 || motions.rows() < std::max(2, pairs)) {
    return absl::InvalidArgumentError(absl::StrCat("Diversity: ", pairs, " pairs from ", motions.rows(),
                                                   " motions; it needs at least as many motions as pairs"));
  }
  std::mt19937 rng(seed);
  return MeanPairDistance(motions, pairs, rng);
}

absl::StatusOr<double> MultiModality(const std::vector<Embeddings>& per_text, int pairs, uint32_t seed) {
  if (per_text.empty() || pairs < 1) return absl::InvalidArgumentError("MultiModality: no texts or no pairs");
  std::mt19937 rng(seed);
  double sum = 0;
  for (size_t t = 0; t < per_text.size(); ++t) {
    if (per_text[t].rows() < 2) {
      return absl::InvalidArgumentError(absl::StrCat("MultiModality: text ", t, " has ", per_text[t].rows(),
                                                     " motions; it needs 2 at least"));
    }
    sum += MeanPairDistance(per_text[t], pairs, rng);
  }
  return sum / per_text.size();
}

Interval ConfidenceInterval(const std::vector<double>& values) {
  Interval out;
  if (values.empty()) return out;
  const double n = static_cast<double>(values.size());
  out.mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  if (values.size() < 2) return out;
  double squares = 0;
  for (double v : values) squares += (v - out.mean) * (v - out.mean);
  out.half_width = 1.96 * std::sqrt(squares / (n - 1)) / std::sqrt(n);
  return out;
}

}  // namespace smd
