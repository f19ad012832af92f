// Motion features that describe a movement and not the body making it: the per-frame
// representation of HumanML3D (Guo et al. 2022, "Generating Diverse and Natural 3D Human
// Motions from Text"), which the motion evaluator reads.
//
//   SMD_ASSIGN_OR_RETURN(FeatureSkeleton skeleton, MakeFeatureSkeleton(parents, rest_joints));
//   SMD_ASSIGN_OR_RETURN(FeatureRows f, MotionFeatures(motion.joints, motion.fps,
//                                                      motion.parents, skeleton, "walk.npz"));
//   // f: [frames - 1, 263] at 20 fps
//
// From joint positions (regressed from the meshes, or a dataset's), in order:
//  1. resampled to kFeatureFps by linear interpolation;
//  2. retargeted onto the reference skeleton: every bone keeps its direction and takes the
//     reference length, and the root's path is scaled by the reference leg length over the
//     motion's, so that a tall and a short body making the same movement give the same
//     features;
//  3. the lowest foot joint of the clip put at y = 0, the root's frame-0 position at x = z = 0,
//     frame 0 facing +Z.
// Then, for every frame f but the last (velocities look one frame ahead), with the heading
// θ_f the direction the hips and shoulders face, about +Y:
//   [0]        root angular velocity about +Y, θ_{f+1} - θ_f (radians per frame)
//   [1, 2]     root velocity on the ground (x, z) in the heading frame of f (metres per frame)
//   [3]        root height
//   [4, 67)    joints 1..21 relative to the root on the ground (x, z; y is the height), in
//              the heading frame
//   [67, 193)  joints 1..21's rotations relative to their parent, 6-D (the rotation matrix's
//              first two columns, Zhou et al. 2019), from the bone directions (each joint
//              turns its rest bone onto the posed one by the shortest rotation; the root's
//              rotation is its heading; joints without a child in the 22 keep identity)
//   [193, 259) the 22 joints' velocities in the heading frame (metres per frame)
//   [259, 263) foot contacts, 1 or 0: left ankle, left foot, right ankle, right foot, in
//              contact when the joint moves less than sqrt(0.002) m (4.5 cm) to frame f+1
// Not normalised: the evaluator scales them by its own statistics.
#ifndef SMD_CORE_EVAL_MOTION_FEATURES_H_
#define SMD_CORE_EVAL_MOTION_FEATURES_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"

namespace smd {

using FeatureRows = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// SMPL's first 22 joints (pelvis to wrists; the hands are left out, as in HumanML3D).
inline constexpr int kFeatureJoints = 22;
inline constexpr double kFeatureFps = 20;
inline constexpr int kMotionFeatureWidth = 4 + 3 * 21 + 6 * 21 + 3 * 22 + 4;  // 263

// SMPL's parents of its first 22 joints: the skeleton MotionFeatures reads.
const std::vector<int>& FeatureSkeletonParents();

// The reference skeleton motions are retargeted onto: its rest (T-pose) joints.
struct FeatureSkeleton {
  Eigen::Matrix<float, kFeatureJoints, 3, Eigen::RowMajor> rest;  // metres
};

// From a body's rest joints [J, 3] (J >= 22; e.g. a bundle body's regressed template).
// INVALID_ARGUMENT unless the first 22 parents are SMPL's, the values are finite and every
// bone has a length.
absl::StatusOr<FeatureSkeleton> MakeFeatureSkeleton(const std::vector<int>& parents,
                                                    const FeatureRows& rest_joints);

// joints [F, 3J] world metres, +Y up, at `fps`; `parents` [J]. INVALID_ARGUMENT naming
// `source` unless fps is finite and positive, the first 22 parents are SMPL's, the joints
// are finite, the legs have a length, and there are at least 2 frames at kFeatureFps.
absl::StatusOr<FeatureRows> MotionFeatures(const FeatureRows& joints, double fps,
                                           const std::vector<int>& parents,
                                           const FeatureSkeleton& skeleton,
                                           const std::string& source);

}  // namespace smd

#endif  // SMD_CORE_EVAL_MOTION_FEATURES_H_
