// AMASS motion files (.npz, SMPL+H "poses" layout), as MotionClips on an SMPL or SMPL-H
// BodyModel, for users who have the dataset.
//
//   SMD_ASSIGN_OR_RETURN(BodyModel smplh, ImportSmplNpz(...));   // core/body/smpl_import.h
//   AmassOptions options;
//   options.fps = 20;
//   SMD_ASSIGN_OR_RETURN(MotionClip clip, ReadAmassFile("CMU/02/02_01_poses.npz", smplh, options));
//
// Arrays read: poses [F, 3 J'] axis-angle radians (J' = 52 for SMPL-H: 22 body joints,
// then 15 + 15 hand joints; 24 for SMPL; 55 for SMPL-X), trans [F, 3] metres, betas [S'']
// (optional: mean shape when absent), mocap_framerate (or mocap_frame_rate) scalar Hz,
// gender (optional; only when stored as bytes, see AmassInfo).
//
// Joints. When J' equals the body's joint count every rotation is copied; otherwise the
// first 22 (the body joints SMPL, SMPL-H and SMPL-X share) are copied and the body's
// remaining joints (SMPL's two hand joints, or SMPL-H's fingers) are left at zero.
//
// Axes. AMASS's world is Z-up (the SMPL body itself is Y-up in its own frame), MotionClip's
// is +Y up, so the whole posed body is rotated by R = -90 degrees about X ((x, y, z) ->
// (x, z, -y)): the root orientation becomes R * root and, because SMPL rotates about the
// shaped pelvis joint J0, the translation becomes R (J0 + trans) - J0. The floor is not
// shifted: AMASS clips already stand on their floor.
#ifndef SMD_CORE_DATA_AMASS_H_
#define SMD_CORE_DATA_AMASS_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/body/body_model.h"
#include "core/motion/motion_clip.h"
#include "core/util/npz.h"

namespace smd {

struct AmassOptions {
  double fps = 20;          // output frame rate; <= 0 keeps the file's
  bool z_up_to_y_up = true;  // apply the fixed axis change above
};

// What the file said beyond the clip.
struct AmassInfo {
  std::string gender;        // "male", "female", "neutral" or "" when unreadable/absent
  double source_fps = 0;
  int source_joints = 0;     // J'
  int source_shape_size = 0;  // S''
};

// Converts the arrays of one AMASS file (`source` names it in errors). The clip has
// body.num_joints() rotations, shape = the first min(S'', S) betas, body_model_id =
// body.id; id, subject, captions and action are left empty. INVALID_ARGUMENT naming
// `source` and the array for a missing array, a wrong shape (poses not [F, 3 J'] with
// J' >= 22, trans not [F, 3] with the same F, betas not 1-D), a frame rate that is not a
// positive scalar, non-finite values, or zero frames.
absl::StatusOr<MotionClip> ParseAmass(const NpzArrays& arrays, absl::string_view source,
                                      const BodyModel& body, const AmassOptions& options,
                                      AmassInfo* info = nullptr);

// ReadNpz + ParseAmass; the id is "amass/<parent dir>/<stem>" and the subject
// "amass/<parent dir>" (AMASS's DATASET/SUBJECT/clip_poses.npz layout). Errors as
// ReadNpz (note: an archive whose gender is a NumPy unicode string, '<U', is refused by
// ReadNpz) and ParseAmass.
absl::StatusOr<MotionClip> ReadAmassFile(const std::string& path, const BodyModel& body,
                                         const AmassOptions& options, AmassInfo* info = nullptr);

}  // namespace smd

#endif  // SMD_CORE_DATA_AMASS_H_
