#include "core/motion/motion_clip.h"

#include "absl/strings/str_cat.h"

namespace smd {

absl::Status ValidateMotionClip(const MotionClip& clip, int num_joints) {
  auto error = [&](absl::string_view problem) {
    return absl::InvalidArgumentError(absl::StrCat("motion clip '", clip.id, "': ", problem));
  };
  if (!(clip.fps > 0)) return error("fps must be positive");
  if (clip.num_frames() == 0) return error("no frames");
  if (clip.root_translation.cols() != 3) return error("root_translation must be [F, 3]");
  if (clip.joint_rotations.rows() != clip.root_translation.rows()) {
    return error(absl::StrCat("joint_rotations has ", clip.joint_rotations.rows(),
                              " frames, root_translation ", clip.root_translation.rows()));
  }
  if (clip.joint_rotations.cols() != 3 * num_joints) {
    return error(absl::StrCat("joint_rotations has ", clip.joint_rotations.cols(),
                              " columns, expected 3 x ", num_joints, " joints"));
  }
  if (!clip.root_translation.allFinite()) return error("root_translation has a non-finite value");
  if (!clip.joint_rotations.allFinite()) return error("joint_rotations has a non-finite value");
  return absl::OkStatus();
}

}  // namespace smd
