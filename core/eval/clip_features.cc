#include "core/eval/clip_features.h"

#include "absl/strings/str_cat.h"
#include "core/data/canonical_motion.h"
#include "core/util/status_macros.h"

namespace smd {

absl::StatusOr<FeatureSkeleton> BodyFeatureSkeleton(const BodyModel& body) {
  const Eigen::MatrixXf rest = body.j_regressor * body.v_template;
  return MakeFeatureSkeleton(body.parents, FeatureRows(rest));
}

FeatureRows RegressedJoints(const BodyModel& body, const FrameBatch& vertices) {
  const int frames = static_cast<int>(vertices.rows()), J = body.num_joints(), N = body.num_vertices();
  FeatureRows joints(frames, 3 * J);
  using Mesh3 = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
  for (int f = 0; f < frames; ++f) {
    const Mesh3 j = body.j_regressor * Eigen::Map<const Mesh3>(vertices.row(f).data(), N, 3);
    joints.row(f) = Eigen::Map<const Eigen::RowVectorXf>(j.data(), 3 * J);
  }
  return joints;
}

absl::StatusOr<FeatureRows> ClipJointPositions(const BodyModel& body, const BodyModelTensors& tensors,
                                               const MotionClip& clip) {
  SMD_ASSIGN_OR_RETURN(PosedClip posed, PoseClip(tensors, clip));
  return RegressedJoints(body, posed.vertices);
}

absl::StatusOr<FeatureRows> ClipFeatures(const BodyModel& body, const BodyModelTensors& tensors,
                                         const MotionClip& clip, const FeatureSkeleton& skeleton) {
  SMD_ASSIGN_OR_RETURN(FeatureRows joints, ClipJointPositions(body, tensors, clip));
  return MotionFeatures(joints, clip.fps, body.parents, skeleton, absl::StrCat("clip ", clip.id));
}

absl::StatusOr<FeatureRows> MeshMotionFeatures(const MeshMotion& motion, const FeatureSkeleton& skeleton,
                                               const std::string& source) {
  return MotionFeatures(motion.joints, motion.fps, motion.parents, skeleton, source);
}

}  // namespace smd
