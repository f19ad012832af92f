// Retargeting BVH motion onto a BodyModel skeleton through a joint-name mapping
// (core/motion/joint_mapping.h), producing a MotionClip standing on y = 0.
//
//   SMD_ASSIGN_OR_RETURN(JointMapping mapping, ReadJointMapping("models/retarget/cmu_daz_to_smpl.json"));
//   RetargetOptions options;
//   options.fps = 20;
//   options.drop_first_frame = true;   // CMU conversions prepend a T-pose
//   SMD_ASSIGN_OR_RETURN(MotionClip clip, ImportBvhFile("02_01.bvh", body, mapping, options));
//
// Method. Both skeletons are compared in their rest poses (the target's: all rotations
// zero; the source's: the mapping's "source_rest"). For each mapped target joint j with
// source joint s, the source's world rotation delta D(s) = G_src(frame, s) G_src(rest, s)^-1
// (in target axes, after the mapping's up/forward change of basis) becomes the target's
// world rotation, composed with the fixed rest alignment A(j) (identity unless the
// mapping asks for bone-direction alignment): G(j) = D(s) A(j). Unmapped target joints
// keep their parent's world rotation. SMPL local rotations are G(parent)^-1 G(j), as
// axis-angle. The root follows the source root's position scaled to the target body (the
// ratio of the two rest hip heights, measured from the root to the lowest mapped joint),
// and the root height is corrected per frame so that the feet reach y = 0 where they are
// planted (GroundClipAtContacts, core/motion/clip_grounding.h). Why per frame: copying
// rotations onto legs and feet proportioned differently from the performer's leaves the
// stance foot a different height in each phase of the gait. Measured on the procedural
// body: the lowest vertex is a toe in almost every frame (CMU's Daz skeleton has no toe
// joint, so the body's toes follow the ankle rigidly) and its height spans 0-7 cm over a
// walk cycle, so one constant shift grounded on the 10th percentile (the deepest toe
// dips) left the median frame 2-5.6 cm in the air. Where a foot would still be below the
// ground after that shift (a landing), its leg is bent by two-bone IK to raise it, the
// foot keeping its orientation, and only what is left is lifted by the root: lifting the
// root alone bounced the body by 3-22 cm between 20 fps frames of the CMU clips, now by at
// most 1.4 cm (RetargetReport::max_ground_step).
#ifndef SMD_CORE_MOTION_BVH_RETARGET_H_
#define SMD_CORE_MOTION_BVH_RETARGET_H_

#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/body/body_forward.h"
#include "core/body/body_model.h"
#include "core/motion/bvh.h"
#include "core/motion/clip_grounding.h"
#include "core/motion/joint_mapping.h"
#include "core/motion/motion_clip.h"

namespace smd {

struct RetargetOptions {
  double fps = 20;                // output frame rate; <= 0 keeps the source's
  bool drop_first_frame = false;  // drop a leading T-pose frame before resampling
  // Source units in metres (CMU's Daz-style files: 0.01 would be a guess). 0 estimates it
  // as target hip height / source hip height, i.e. assumes the subject had the target's
  // proportions; reported in RetargetReport.
  double metres_per_unit = 0;
  // true: the root path is scaled by the hip-height ratio, so strides fit the target's
  // legs (feet do not slide); false: the source's path in metres (metres_per_unit).
  bool scale_root_to_body = true;
  std::vector<float> shape;  // [S'] target shape coefficients (S' <= S); empty: mean shape
  bool ground = true;        // shift the clip so its feet reach y = 0
  // true: per-frame root-height correction at detected foot contacts
  // (GroundClipAtContacts with `contact`, whose ground_percentile is its provisional
  // ground); false: one constant shift (GroundClip with ground_percentile).
  bool contact_grounding = true;
  ContactGroundingOptions contact;
  // Of the per-frame lowest vertex, for the constant shift when contact_grounding is
  // false; see GroundClip. 0.1: the CMU clips' per-frame lowest vertex spreads by 2-3 cm
  // between the 10th and 20th percentile (retargeting error).
  double ground_percentile = 0.1;
  // The body's tensors for grounding (float32, CPU), to avoid re-creating them per clip;
  // null: created from `body`. Not owned; must outlive the call.
  const BodyModelTensors* body_tensors = nullptr;
};

// What retargeting measured, lengths in metres unless noted.
struct RetargetReport {
  double source_hip_height = 0;  // source units
  double target_hip_height = 0;
  double metres_per_unit = 0;    // given or estimated
  double root_scale = 0;         // metres per source unit applied to the root path
  double ground_shift = 0;       // subtracted from the root's y (mean over frames)
  int contact_frames = 0;        // frames grounded at a foot contact (contact_grounding)
  double max_ground_step = 0;    // largest frame-to-frame change of the root's y correction
};

// Retargets `bvh` onto `body` (see the file comment). The clip has body.num_joints()
// rotations per frame, clip.shape = options.shape, clip.body_model_id = body.id; id,
// subject, captions and action are left empty. INVALID_ARGUMENT for mapping errors (see
// ResolveJointMapping), a BVH with no frames (or only the dropped one), a degenerate rest
// skeleton (non-positive hip height along +Y, when the hip-height ratio is needed:
// scale_root_to_body or metres_per_unit == 0), or shape longer than the body's shape
// space. Errors of the grounding pass (core/motion/clip_grounding.h) are passed on.
absl::StatusOr<MotionClip> RetargetBvh(const BvhMotion& bvh, const BodyModel& body,
                                       const JointMapping& mapping,
                                       const RetargetOptions& options,
                                       RetargetReport* report = nullptr);

// ReadBvh + RetargetBvh; the clip's id is "bvh/<file stem>", its subject "bvh/<stem up to
// the first '_'>" (CMU's SS_CC naming), and when `descriptions` (clip stem ->
// description, see core/motion/motion_descriptions.h) has the stem, the description is
// the caption and the action is ActionLabelFromDescription of it ("other" otherwise).
// Errors as ReadBvh and RetargetBvh.
absl::StatusOr<MotionClip> ImportBvhFile(const std::string& path, const BodyModel& body,
                                         const JointMapping& mapping,
                                         const RetargetOptions& options,
                                         const std::map<std::string, std::string>* descriptions = nullptr,
                                         RetargetReport* report = nullptr);

}  // namespace smd

#endif  // SMD_CORE_MOTION_BVH_RETARGET_H_
