#include "core/motion/foot_locking.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace smd {

absl::StatusOr<FootLockReport> LockPlantedFeet(const FootLockOptions& options,
                                               const std::vector<std::vector<int>>& feet,
                                               MeshMotion* motion) {
  const int F = motion->num_frames(), N = motion->num_vertices();
  if (F == 0) return absl::InvalidArgumentError("foot locking: the motion has no frames");
  if (!(motion->fps > 0)) return absl::InvalidArgumentError("foot locking: fps must be positive");
  for (size_t f = 0; f < feet.size(); ++f) {
    for (int v : feet[f]) {
      if (v < 0 || v >= N) {
        return absl::InvalidArgumentError(absl::StrCat("foot locking: foot ", f, " vertex ", v,
                                                       " is outside [0, ", N, ")"));
      }
    }
  }
  const MeshMotion::Rows& p = motion->vertices;
  const double max_step = options.max_planted_speed / motion->fps;
  // offset[f]: the horizontal (x, z) translation added to frame f.
  std::vector<double> offset_x(F, 0.0), offset_z(F, 0.0);
  FootLockReport report;
  double correction_sum = 0;
  for (int f = 0; f + 1 < F; ++f) {
    double dx = 0, dz = 0;
    int weight = 0;
    for (const std::vector<int>& foot : feet) {
      double fx = 0, fz = 0;
      int touching = 0;
      for (int v : foot) {
        if (p(f, 3 * v + 1) > options.contact_height || p(f + 1, 3 * v + 1) > options.contact_height) continue;
        fx += p(f + 1, 3 * v) - p(f, 3 * v);
        fz += p(f + 1, 3 * v + 2) - p(f, 3 * v + 2);
        ++touching;
      }
      if (touching < options.min_touching_vertices) continue;
      if (std::hypot(fx / touching, fz / touching) > max_step) continue;  // swinging, not planted
      dx += fx;
      dz += fz;
      weight += touching;
    }
    offset_x[f + 1] = offset_x[f];
    offset_z[f + 1] = offset_z[f];
    if (weight == 0) continue;
    offset_x[f + 1] -= dx / weight;
    offset_z[f + 1] -= dz / weight;
    ++report.planted_steps;
    correction_sum += std::hypot(dx / weight, dz / weight);
  }
  std::vector<Eigen::Vector3f> offsets;
  for (int f = 0; f < F; ++f) {
    offsets.emplace_back(static_cast<float>(offset_x[f]), 0.0f, static_cast<float>(offset_z[f]));
  }
  ShiftFrames(offsets, motion);
  if (report.planted_steps > 0) report.mean_correction = static_cast<float>(correction_sum / report.planted_steps);
  report.total_offset = static_cast<float>(std::hypot(offset_x[F - 1], offset_z[F - 1]));
  return report;
}

}  // namespace smd
