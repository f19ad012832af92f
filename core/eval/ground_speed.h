// How fast a motion travels over the ground: the mean horizontal speed of its root.
//
//   double v = GroundSpeed(motion.root_translation, motion.fps);   // m/s
//
// The root's x-z path is sampled every `sample_seconds` and its length divided by the
// sampled span, so a circling walk counts at its walking speed (its start-to-end distance
// would not), while the pelvis' sway within a step and frame-to-frame jitter, which are
// not travel, mostly fall between samples. `smd eval shape` reports it for generated
// motion (foot locking bends the legs and leaves the root, so it does not change it) and
// for real motion of the same bodies and action.
#ifndef SMD_CORE_EVAL_GROUND_SPEED_H_
#define SMD_CORE_EVAL_GROUND_SPEED_H_

#include <Eigen/Core>

namespace smd {

// root_translation: [F, 3] metres, +Y up; fps > 0. Frames after the last whole sample
// step are left out. 0 when the motion is shorter than one sample step.
double GroundSpeed(const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& root_translation,
                   double fps, double sample_seconds = 0.5);

}  // namespace smd

#endif  // SMD_CORE_EVAL_GROUND_SPEED_H_
