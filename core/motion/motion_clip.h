// One motion of one subject on a BodyModel skeleton: what every motion source (the
// procedural library, BVH, AMASS) produces and the dataset builder consumes.
//
//   MotionClip clip;
//   clip.fps = 20;
//   clip.root_translation.resize(frames, 3);     // metres, world, +Y up
//   clip.joint_rotations.resize(frames, 3 * J);  // axis-angle, SMPL pose layout
//
// Rotations follow SMPL: joint 0's rotation is the root orientation in world space, every
// other joint's is relative to its parent, all axis-angle in radians; the posed body is
// BodyForward(shape, pose, root_translation) (core/body/body_forward.h).
#ifndef SMD_CORE_MOTION_MOTION_CLIP_H_
#define SMD_CORE_MOTION_MOTION_CLIP_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/status.h"

namespace smd {

using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct MotionClip {
  std::string id;       // unique within a dataset, e.g. "procedural/walk/000123", "cmu/02_01"
  std::string subject;  // the body's identity: splits are disjoint by subject
  std::string body_model_id;  // BodyModel::id the rotations are for
  double fps = 0;
  std::vector<float> shape;     // [S] shape coefficients of the subject on that body model
  RowMatrixXf root_translation;  // [F, 3] metres: where joint 0 is placed
  RowMatrixXf joint_rotations;   // [F, 3 * J] axis-angle radians
  std::string action;            // action label, e.g. "walk"
  std::vector<std::string> captions;  // natural-language descriptions

  int num_frames() const { return static_cast<int>(root_translation.rows()); }
  int num_joints() const { return static_cast<int>(joint_rotations.cols() / 3); }
  double seconds() const { return fps > 0 ? num_frames() / fps : 0; }
};

// OK if fps > 0, there is at least one frame, both arrays have the same frame count,
// joint_rotations has 3 * num_joints columns and every value is finite. Otherwise
// INVALID_ARGUMENT naming the clip id and the field.
absl::Status ValidateMotionClip(const MotionClip& clip, int num_joints);

}  // namespace smd

#endif  // SMD_CORE_MOTION_MOTION_CLIP_H_
