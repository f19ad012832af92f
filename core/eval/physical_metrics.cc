#include "core/eval/physical_metrics.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace smd {

absl::StatusOr<PhysicalMetrics> ComputePhysicalMetrics(
    const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& frames,
    int num_vertices, const std::vector<std::vector<int>>& feet,
    const PhysicalMetricsOptions& options) {
  if (frames.rows() == 0) return absl::InvalidArgumentError("physical metrics: no frames");
  if (frames.cols() != Eigen::Index{num_vertices} * 3) {
    return absl::InvalidArgumentError(absl::StrCat("physical metrics: frames have ", frames.cols(),
                                                   " values per row, expected ", num_vertices * 3));
  }
  for (size_t f = 0; f < feet.size(); ++f) {
    for (int v : feet[f]) {
      if (v < 0 || v >= num_vertices) {
        return absl::InvalidArgumentError(
            absl::StrCat("physical metrics: foot ", f, " vertex ", v, " out of range"));
      }
    }
  }
  constexpr double kMm = 1000.0;
  PhysicalMetrics m;
  const Eigen::Index count = frames.rows();
  for (Eigen::Index f = 0; f < count; ++f) {
    float lowest = frames(f, 1);
    for (int v = 1; v < num_vertices; ++v) lowest = std::min(lowest, frames(f, 3 * v + 1));
    const double height = (lowest - options.ground_height) * kMm;
    const double penetration = std::max(0.0, -height), floating = std::max(0.0, height);
    m.penetration_mm += penetration / count;
    m.floating_mm += floating / count;
    m.max_penetration_mm = std::max(m.max_penetration_mm, penetration);
    m.max_floating_mm = std::max(m.max_floating_mm, floating);
  }
  const float contact = options.ground_height + options.contact_height;
  double skating_sum = 0;
  for (Eigen::Index f = 0; f + 1 < count; ++f) {
    for (const std::vector<int>& foot : feet) {
      double displacement = 0;
      int touching = 0;
      for (int v : foot) {
        if (frames(f, 3 * v + 1) > contact || frames(f + 1, 3 * v + 1) > contact) continue;
        const double dx = frames(f + 1, 3 * v) - frames(f, 3 * v);
        const double dz = frames(f + 1, 3 * v + 2) - frames(f, 3 * v + 2);
        displacement += std::sqrt(dx * dx + dz * dz);
        ++touching;
      }
      if (touching == 0) continue;
      const double step = displacement / touching * kMm;
      skating_sum += step;
      m.max_skating_mm = std::max(m.max_skating_mm, step);
      ++m.contact_steps;
    }
  }
  if (m.contact_steps > 0) m.skating_mm = skating_sum / m.contact_steps;
  return m;
}

}  // namespace smd
