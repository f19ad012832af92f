// Pelvis height of a gait chosen for smooth legs: a Gauss-Newton least-squares fit that
// keeps the leg joints' angular accelerations small under each frame's reach limit.
// Private to core/motion.
//
//   std::vector<float> h = SmoothPelvisHeights(limit, preferred, initial, fps, leg_angles);
#ifndef SMD_CORE_MOTION_INTERNAL_PELVIS_HEIGHT_H_
#define SMD_CORE_MOTION_INTERNAL_PELVIS_HEIGHT_H_

#include <functional>
#include <vector>

#include <Eigen/Core>

namespace smd {
namespace motion_internal {

// Leg joint angles (radians, any fixed number of components: axis-angle of hips, knees
// and ankles) of frame f with the pelvis at height h (metres). Legs are re-solved by IK for
// every call, so the feet stay where the gait put them whatever the height.
using LegAnglesAtHeight = std::function<Eigen::VectorXf(int f, float h)>;

// Why: near full extension a knee's angle is extremely sensitive to the hip-ankle
// distance, so a pelvis height that is merely smooth (C1) still makes the knees snap at
// heel strike. This minimises, over the per-frame heights h_f,
//   sum_f |second difference of the leg angles|^2
//   + w_height |second difference of h|^2 + w_preferred |h - preferred|^2
// subject to h_f <= limit_f (what the legs reach), starting from `initial` (feasible).
// All vectors have one entry per frame, `fps` frames per second. Deterministic.
std::vector<float> SmoothPelvisHeights(const std::vector<float>& limit,
                                       const std::vector<float>& preferred,
                                       const std::vector<float>& initial, float fps,
                                       const LegAnglesAtHeight& leg_angles);

}  // namespace motion_internal
}  // namespace smd

#endif  // SMD_CORE_MOTION_INTERNAL_PELVIS_HEIGHT_H_
