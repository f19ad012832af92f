// Physical plausibility of a mesh motion against a flat ground (paper §4, with the
// definitions fixed: the authors' script took the minimum over all axes and swapped feet).
//
//   PhysicalMetricsOptions options;            // ground y = 0, contact within 5 mm
//   SMD_ASSIGN_OR_RETURN(PhysicalMetrics m,
//       ComputePhysicalMetrics(frames, num_vertices, {left_foot, right_foot}, options));
//   // m.penetration_mm, m.floating_mm, m.skating_mm
//
// Definitions (all in mm, the motion in metres, +Y up):
// - penetration: per frame, depth of the lowest vertex below the ground (0 if above);
//   reported as the mean over frames and the maximum.
// - floating: per frame, height of the lowest vertex above the ground (0 if below);
//   mean and maximum. A walking body always has a foot down, so its floating is ~0.
// - skating: a foot vertex is in contact in a frame when it is at most contact_height
//   above the ground. Between consecutive frames, each foot's skating is the mean
//   horizontal (XZ) displacement of its vertices in contact in both frames; the clip's
//   skating is the mean over every (frame pair, foot) with such vertices, and the max.
//   Rolling from heel to toe changes which vertices touch, not where they are, so a
//   planted foot scores ~0 while a sliding one scores its sliding distance per frame.
#ifndef SMD_CORE_EVAL_PHYSICAL_METRICS_H_
#define SMD_CORE_EVAL_PHYSICAL_METRICS_H_

#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"

namespace smd {

struct PhysicalMetricsOptions {
  float ground_height = 0.0f;    // metres
  float contact_height = 0.005f;  // metres: 5 mm, the authors' contact threshold
};

struct PhysicalMetrics {
  double penetration_mm = 0, max_penetration_mm = 0;
  double floating_mm = 0, max_floating_mm = 0;
  double skating_mm = 0, max_skating_mm = 0;  // per frame step
  int contact_steps = 0;  // (frame pair, foot) samples that entered the skating mean
};

// frames: [F, N * 3] row-major (each row one frame's vertices, metres).
// feet: vertex index sets, one per foot (usually left and right).
// INVALID_ARGUMENT if there are no frames, a row is not N * 3 values or an index is
// outside [0, N).
absl::StatusOr<PhysicalMetrics> ComputePhysicalMetrics(
    const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& frames,
    int num_vertices, const std::vector<std::vector<int>>& feet,
    const PhysicalMetricsOptions& options = {});

}  // namespace smd

#endif  // SMD_CORE_EVAL_PHYSICAL_METRICS_H_
