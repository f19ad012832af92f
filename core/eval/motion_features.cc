#include "core/eval/motion_features.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "absl/strings/str_cat.h"

namespace smd {
namespace {

constexpr int J = kFeatureJoints;
using Pose = Eigen::Matrix<float, J, 3, Eigen::RowMajor>;

enum : int { kPelvis = 0, kLeftHip = 1, kRightHip = 2, kLeftKnee = 4, kRightKnee = 5,
             kLeftAnkle = 7, kRightAnkle = 8, kSpine3 = 9, kLeftFoot = 10, kRightFoot = 11,
             kNeck = 12, kLeftShoulder = 16, kRightShoulder = 17 };

// The child whose bone a joint's rotation turns: the only one, or for the spine's top the
// neck; -1 for joints without a child among the 22. The pelvis' rotation is its heading.
int ChainChild(int j) {
  if (j == kSpine3) return kNeck;
  const std::vector<int>& parents = FeatureSkeletonParents();
  for (int c = j + 1; c < J; ++c) {
    if (parents[c] == j) return c;
  }
  return -1;
}

absl::Status CheckParents(const std::vector<int>& parents, const std::string& source) {
  const std::vector<int>& want = FeatureSkeletonParents();
  if (parents.size() < want.size() || !std::equal(want.begin(), want.end(), parents.begin())) {
    return absl::InvalidArgumentError(absl::StrCat(
        source, ": the skeleton is not SMPL's (its first 22 joints' parents differ), which the "
                "motion features are defined on"));
  }
  return absl::OkStatus();
}

Eigen::Vector3f Joint(const Pose& p, int j) { return p.row(j).transpose(); }

float LegLength(const Pose& p) {
  return 0.5f * ((Joint(p, kLeftHip) - Joint(p, kLeftKnee)).norm() +
                 (Joint(p, kLeftKnee) - Joint(p, kLeftAnkle)).norm() +
                 (Joint(p, kRightHip) - Joint(p, kRightKnee)).norm() +
                 (Joint(p, kRightKnee) - Joint(p, kRightAnkle)).norm());
}

// The direction the hips and shoulders face, as an angle about +Y from +Z. SMPL faces +Z
// with its left side at +X, so forward = across × up.
float Heading(const Pose& p) {
  const Eigen::Vector3f across = (Joint(p, kLeftHip) - Joint(p, kRightHip)) +
                                 (Joint(p, kLeftShoulder) - Joint(p, kRightShoulder));
  const Eigen::Vector3f forward = across.cross(Eigen::Vector3f::UnitY());
  return std::atan2(forward.x(), forward.z());
}

Eigen::Matrix3f RotationY(float angle) {
  return Eigen::AngleAxisf(angle, Eigen::Vector3f::UnitY()).toRotationMatrix();
}

float WrapAngle(float a) {
  return std::atan2(std::sin(a), std::cos(a));
}

// Linear interpolation of the joints to kFeatureFps.
std::vector<Pose> Resampled(const FeatureRows& joints, double fps) {
  const int frames = static_cast<int>(joints.rows());
  const int out_frames = static_cast<int>(std::floor((frames - 1) * kFeatureFps / fps + 1e-9)) + 1;
  std::vector<Pose> out(out_frames);
  for (int i = 0; i < out_frames; ++i) {
    const double t = i * fps / kFeatureFps;
    const int a = std::min(static_cast<int>(std::floor(t)), frames - 1);
    const int b = std::min(a + 1, frames - 1);
    const float w = static_cast<float>(t - a);
    for (int j = 0; j < J; ++j) {
      for (int k = 0; k < 3; ++k) {
        out[i](j, k) = (1 - w) * joints(a, 3 * j + k) + w * joints(b, 3 * j + k);
      }
    }
  }
  return out;
}

// Steps 2 and 3 of the header: bones of the reference's lengths, on the floor, at the
// origin, facing +Z at frame 0.
void Retarget(const FeatureSkeleton& skeleton, float scale, std::vector<Pose>& poses) {
  const std::vector<int>& parents = FeatureSkeletonParents();
  for (Pose& p : poses) {
    Pose out;
    out.row(0) = p.row(0) * scale;
    for (int c = 1; c < J; ++c) {
      const Eigen::Vector3f rest_bone = Joint(skeleton.rest, c) - Joint(skeleton.rest, parents[c]);
      const Eigen::Vector3f bone = Joint(p, c) - Joint(p, parents[c]);
      const float n = bone.norm();
      const Eigen::Vector3f direction = n > 1e-6f ? Eigen::Vector3f(bone / n) : rest_bone.normalized();
      out.row(c) = out.row(parents[c]) + rest_bone.norm() * direction.transpose();
    }
    p = out;
  }
  float floor = poses[0](kLeftAnkle, 1);
  for (const Pose& p : poses) {
    for (int j : {kLeftAnkle, kRightAnkle, kLeftFoot, kRightFoot}) floor = std::min(floor, p(j, 1));
  }
  const Eigen::Vector3f origin(poses[0](0, 0), floor, poses[0](0, 2));
  const Eigen::Matrix3f face = RotationY(-Heading(poses[0]));
  for (Pose& p : poses) {
    for (int j = 0; j < J; ++j) p.row(j) = (face * (Joint(p, j) - origin)).transpose();
  }
}

// Each joint's rotation relative to its parent (module comment), row-major 3x3 per joint.
std::vector<Eigen::Matrix3f> LocalRotations(const FeatureSkeleton& skeleton, const Pose& p, float heading) {
  const std::vector<int>& parents = FeatureSkeletonParents();
  std::vector<Eigen::Matrix3f> local(J, Eigen::Matrix3f::Identity()), global(J);
  global[0] = RotationY(heading);
  local[0] = global[0];
  for (int j = 1; j < J; ++j) {
    const int c = ChainChild(j);
    if (c >= 0) {
      const Eigen::Vector3f rest_bone = Joint(skeleton.rest, c) - Joint(skeleton.rest, j);
      const Eigen::Vector3f bone = global[parents[j]].transpose() * (Joint(p, c) - Joint(p, j));
      local[j] = Eigen::Quaternionf::FromTwoVectors(rest_bone, bone).toRotationMatrix();
    }
    global[j] = global[parents[j]] * local[j];
  }
  return local;
}

}  // namespace

const std::vector<int>& FeatureSkeletonParents() {
  static const std::vector<int>* parents =
      new std::vector<int>{-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19};
  return *parents;
}

absl::StatusOr<FeatureSkeleton> MakeFeatureSkeleton(const std::vector<int>& parents,
                                                    const FeatureRows& rest_joints) {
  const std::string source = "feature skeleton";
  if (absl::Status s = CheckParents(parents, source); !s.ok()) return s;
  if (rest_joints.rows() < J || rest_joints.cols() != 3 || !rest_joints.allFinite()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": the rest joints are not [J >= 22, 3] and finite"));
  }
  FeatureSkeleton skeleton;
  skeleton.rest = rest_joints.topRows(J);
  for (int c = 1; c < J; ++c) {
    if ((Joint(skeleton.rest, c) - Joint(skeleton.rest, parents[c])).norm() < 1e-4f) {
      return absl::InvalidArgumentError(absl::StrCat(source, ": bone ", parents[c], " -> ", c, " has no length"));
    }
  }
  return skeleton;
}

absl::StatusOr<FeatureRows> MotionFeatures(const FeatureRows& joints, double fps,
                                           const std::vector<int>& parents,
                                           const FeatureSkeleton& skeleton,
                                           const std::string& source) {
  if (!std::isfinite(fps) || fps <= 0) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": fps ", fps, " is not a positive number"));
  }
  if (absl::Status s = CheckParents(parents, source); !s.ok()) return s;
  if (joints.cols() != 3 * static_cast<int64_t>(parents.size())) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": the joints have ", joints.cols(),
                                                   " columns, not 3 per joint of the skeleton (",
                                                   3 * parents.size(), ")"));
  }
  if (!joints.allFinite()) return absl::InvalidArgumentError(absl::StrCat(source, ": a joint position is not finite"));
  if (joints.rows() < 1 || (joints.rows() - 1) * kFeatureFps / fps < 1 - 1e-9) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": ", joints.rows(), " frames at ", fps,
                                                   " fps is shorter than 2 frames at ", kFeatureFps, " fps"));
  }
  std::vector<Pose> poses = Resampled(joints, fps);
  std::vector<float> legs;
  for (const Pose& p : poses) legs.push_back(LegLength(p));
  std::nth_element(legs.begin(), legs.begin() + legs.size() / 2, legs.end());
  const float leg = legs[legs.size() / 2];
  if (leg < 1e-3f) return absl::InvalidArgumentError(absl::StrCat(source, ": the legs have no length"));
  Retarget(skeleton, LegLength(skeleton.rest) / leg, poses);

  const int frames = static_cast<int>(poses.size()) - 1;
  FeatureRows out(frames, kMotionFeatureWidth);
  std::vector<float> heading(poses.size());
  for (size_t f = 0; f < poses.size(); ++f) heading[f] = Heading(poses[f]);
  for (int f = 0; f < frames; ++f) {
    const Pose& p = poses[f];
    const Pose& next = poses[f + 1];
    const Eigen::Matrix3f to_heading = RotationY(-heading[f]);
    Eigen::Ref<Eigen::RowVectorXf> row = out.row(f);
    int i = 0;
    row(i++) = WrapAngle(heading[f + 1] - heading[f]);
    const Eigen::Vector3f root_velocity = to_heading * (Joint(next, 0) - Joint(p, 0));
    row(i++) = root_velocity.x();
    row(i++) = root_velocity.z();
    row(i++) = p(0, 1);
    const Eigen::Vector3f ground(p(0, 0), 0, p(0, 2));
    for (int j = 1; j < J; ++j) {
      row.segment<3>(i) = (to_heading * (Joint(p, j) - ground)).transpose();
      i += 3;
    }
    const std::vector<Eigen::Matrix3f> local = LocalRotations(skeleton, p, heading[f]);
    for (int j = 1; j < J; ++j) {
      for (int col = 0; col < 2; ++col) {
        row.segment<3>(i) = local[j].col(col).transpose();
        i += 3;
      }
    }
    for (int j = 0; j < J; ++j) {
      row.segment<3>(i) = (to_heading * (Joint(next, j) - Joint(p, j))).transpose();
      i += 3;
    }
    for (int j : {kLeftAnkle, kLeftFoot, kRightAnkle, kRightFoot}) {
      row(i++) = (Joint(next, j) - Joint(p, j)).squaredNorm() < 0.002f ? 1.0f : 0.0f;
    }
  }
  return out;
}

}  // namespace smd
