// The motion features (core/eval/motion_features.h) of what smd's data and models produce:
// a MotionClip (the procedural library, an imported BVH or AMASS clip) posed on its body,
// and a generated MeshMotion. Joints are regressed from the meshes in both cases, so that
// real and generated motion are measured the same way.
//
//   SMD_ASSIGN_OR_RETURN(FeatureRows f, ClipFeatures(body, tensors, clip, skeleton));
//   SMD_ASSIGN_OR_RETURN(FeatureRows g, MeshMotionFeatures(generated, skeleton, "walk"));
#ifndef SMD_CORE_EVAL_CLIP_FEATURES_H_
#define SMD_CORE_EVAL_CLIP_FEATURES_H_

#include <string>

#include "absl/status/statusor.h"
#include "core/body/body_forward.h"
#include "core/body/body_model.h"
#include "core/eval/motion_features.h"
#include "core/motion/mesh_motion.h"
#include "core/motion/motion_clip.h"
#include "core/spectral/transform.h"

namespace smd {

// The body's rest joints (its regressor applied to its template) as the reference skeleton
// that motions are retargeted onto. MakeFeatureSkeleton's errors.
absl::StatusOr<FeatureSkeleton> BodyFeatureSkeleton(const BodyModel& body);

// The joints [F, 3J] regressed (body.j_regressor) from meshes [F, N * 3] of `body`.
// REQUIRES: N the body's vertex count.
FeatureRows RegressedJoints(const BodyModel& body, const FrameBatch& vertices);

// The joints [F, 3J] regressed (body.j_regressor) from the clip's meshes posed on `body`
// with the clip's shape. PoseClip's errors (core/data/canonical_motion.h).
absl::StatusOr<FeatureRows> ClipJointPositions(const BodyModel& body, const BodyModelTensors& tensors,
                                               const MotionClip& clip);

// MotionFeatures of ClipJointPositions; errors name the clip id.
absl::StatusOr<FeatureRows> ClipFeatures(const BodyModel& body, const BodyModelTensors& tensors,
                                         const MotionClip& clip, const FeatureSkeleton& skeleton);

// MotionFeatures of the motion's regressed joints; errors name `source`.
absl::StatusOr<FeatureRows> MeshMotionFeatures(const MeshMotion& motion, const FeatureSkeleton& skeleton,
                                               const std::string& source);

}  // namespace smd

#endif  // SMD_CORE_EVAL_CLIP_FEATURES_H_
