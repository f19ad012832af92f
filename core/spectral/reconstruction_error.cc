#include "core/spectral/reconstruction_error.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/spectral/transform.h"
#include "core/util/status_macros.h"

namespace smd {

absl::StatusOr<Eigen::VectorXf> PerVertexReconstructionError(const SpectralBasis& basis,
                                                             const Vertices& vertices, int k) {
  if (k < 1 || k > basis.k()) {
    return absl::InvalidArgumentError(
        absl::StrCat("reconstruction error: k = ", k, " outside [1, ", basis.k(), "]"));
  }
  SMD_ASSIGN_OR_RETURN(Coefficients coefficients, SpectralForward(basis, vertices));
  SMD_ASSIGN_OR_RETURN(Vertices reconstructed,
                       SpectralInverse(basis, Coefficients(coefficients.topRows(k))));
  return Eigen::VectorXf((reconstructed - vertices).rowwise().norm());
}

ReconstructionStats SummarizeErrors(int k, const Eigen::VectorXf& errors) {
  ReconstructionStats stats;
  stats.k = k;
  if (errors.size() == 0) return stats;
  std::vector<float> sorted(errors.data(), errors.data() + errors.size());
  std::sort(sorted.begin(), sorted.end());
  double sum = 0;
  for (float e : sorted) sum += e;
  stats.mean = sum / static_cast<double>(sorted.size());
  // Nearest-rank percentile: the smallest value with at least 95 % of values <= it.
  const size_t rank = static_cast<size_t>(std::ceil(0.95 * static_cast<double>(sorted.size())));
  stats.p95 = sorted[std::max<size_t>(rank, 1) - 1];
  stats.max = sorted.back();
  return stats;
}

absl::StatusOr<std::vector<ReconstructionStats>> ReconstructionTable(const SpectralBasis& basis,
                                                                    const Vertices& vertices,
                                                                    const std::vector<int>& ks) {
  std::vector<ReconstructionStats> table;
  for (int k : ks) {
    SMD_ASSIGN_OR_RETURN(Eigen::VectorXf errors, PerVertexReconstructionError(basis, vertices, k));
    table.push_back(SummarizeErrors(k, errors));
  }
  return table;
}

}  // namespace smd
