// The motion-quality metrics of text-to-motion work (Guo et al. 2022; the paper's Tables 2
// and 3), computed on the evaluator's embeddings (core/eval/evaluator_networks.h), rows of
// an [N, E] matrix:
//
//   FID             Fréchet distance between Gaussians fitted to two sets (generated vs real)
//   R-precision     top-1/2/3 retrieval accuracy of a motion's own text among a batch of 32
//   MM-Dist         mean distance between a motion and its own text
//   Diversity       mean distance between random pairs of motions
//   MultiModality   mean distance between random pairs of motions made for the same text
//
// and the 95 % confidence interval of a metric over repeated draws. Random choices take a
// seed and are the same on every platform. Torch-free.
//
//   SMD_ASSIGN_OR_RETURN(double fid, FrechetDistance(generated, real));
//   SMD_ASSIGN_OR_RETURN(RetrievalPrecision r, RetrievalPrecisionOf(motions, texts, 32, seed));
#ifndef SMD_CORE_EVAL_EMBEDDING_METRICS_H_
#define SMD_CORE_EVAL_EMBEDDING_METRICS_H_

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"

namespace smd {

using Embeddings = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// ||μa - μb||² + tr(Σa + Σb - 2 (Σa^½ Σb Σa^½)^½), with unbiased covariances. The matrix
// square roots come from symmetric eigendecompositions (eigenvalues below 0 from rounding
// taken as 0), so the value is real and >= 0 up to rounding. INVALID_ARGUMENT if a set has
// fewer than 2 rows, the widths differ, or a value is not finite.
absl::StatusOr<double> FrechetDistance(const Embeddings& a, const Embeddings& b);

struct RetrievalPrecision {
  std::array<double, 3> top{};  // top-1, top-2, top-3: fraction of motions whose own text is among the k nearest
};

// Rows i of `motion` and `text` are a pair. The pairs are shuffled (seed) and cut into
// batches of `batch`; the last, smaller batch is left out, as in Guo et al. Within a batch
// each motion ranks the batch's texts by Euclidean distance. INVALID_ARGUMENT if the sets
// differ in size or width, batch < 3, or there are fewer than `batch` pairs.
absl::StatusOr<RetrievalPrecision> RetrievalPrecisionOf(const Embeddings& motion, const Embeddings& text,
                                                        int batch, uint32_t seed);

// Mean ||motion_i - text_i||. INVALID_ARGUMENT if the sets differ in size or width or are empty.
absl::StatusOr<double> MatchingDistance(const Embeddings& motion, const Embeddings& text);

// Mean distance between `pairs` pairs of rows: two independent draws (seed) of `pairs` rows
// without replacement, paired in order, as Guo et al. do. INVALID_ARGUMENT unless there are at least `pairs` rows (2 at least).
absl::StatusOr<double> Diversity(const Embeddings& motions, int pairs, uint32_t seed);

// per_text[t]: the embeddings [G, E] of G >= 2 motions made for text t. The mean, over texts,
// of the mean distance between `pairs` pairs of that text's motions drawn as in Diversity
// (with replacement when G < pairs). INVALID_ARGUMENT for no texts or a text with fewer
// than 2 motions.
absl::StatusOr<double> MultiModality(const std::vector<Embeddings>& per_text, int pairs, uint32_t seed);

// The mean of `values` and the half-width of its 95 % confidence interval, 1.96 s / sqrt(n)
// (s the sample standard deviation; 0 for a single value).
struct Interval {
  double mean = 0;
  double half_width = 0;
};
Interval ConfidenceInterval(const std::vector<double>& values);

}  // namespace smd

#endif  // SMD_CORE_EVAL_EMBEDDING_METRICS_H_
