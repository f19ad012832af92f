#include "core/body/internal/procedural_skeleton.h"

namespace smd {
namespace body_internal {

const std::vector<std::string>& JointNames() {
  static const auto* names = new std::vector<std::string>{
      "pelvis",         "left_hip",       "right_hip",   "spine1",      "left_knee",
      "right_knee",     "spine2",         "left_ankle",  "right_ankle", "spine3",
      "left_foot",      "right_foot",     "neck",        "left_collar", "right_collar",
      "head",           "left_shoulder",  "right_shoulder", "left_elbow", "right_elbow",
      "left_wrist",     "right_wrist",    "left_hand",   "right_hand"};
  return *names;
}

const std::vector<int>& JointParents() {
  static const auto* parents = new std::vector<int>{
      -1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};
  return *parents;
}

const std::vector<int>& JointMirror() {
  static const auto* mirror = new std::vector<int>{
      0, 2, 1, 3, 5, 4, 6, 8, 7, 9, 11, 10, 12, 14, 13, 15, 17, 16, 19, 18, 21, 20, 23, 22};
  return *mirror;
}

std::vector<Eigen::Vector3d> DesignedJointPositions() {
  std::vector<Eigen::Vector3d> j(kNumJoints);
  // Heights follow average adult proportions (pelvis ~55% of stature, shoulders ~82%);
  // the spine sits 2-3 cm behind the torso's centre, as the vertebrae do.
  j[kPelvis] = {0.0, 0.940, -0.010};
  j[kLeftHip] = {0.088, 0.875, -0.005};
  j[kSpine1] = {0.0, 1.045, -0.025};
  j[kLeftKnee] = {0.100, 0.490, 0.000};
  j[kSpine2] = {0.0, 1.170, -0.030};
  j[kLeftAnkle] = {0.110, 0.085, -0.030};
  j[kSpine3] = {0.0, 1.235, -0.025};
  j[kLeftFoot] = {0.118, 0.030, 0.105};  // ball of the foot, where the toes bend
  j[kNeck] = {0.0, 1.460, -0.025};
  j[kLeftCollar] = {0.075, 1.385, -0.020};
  j[kHead] = {0.0, 1.545, 0.000};
  j[kLeftShoulder] = {0.185, 1.400, -0.020};
  j[kLeftElbow] = {0.450, 1.400, -0.025};
  j[kLeftWrist] = {0.700, 1.400, -0.020};
  j[kLeftHand] = {0.790, 1.400, -0.020};  // knuckles
  for (int a = 0; a < kNumJoints; ++a) {
    const int b = JointMirror()[a];
    if (b != a && j[a].x() > 0) j[b] = ReflectX(j[a]);
  }
  return j;
}

std::vector<Eigen::Vector3d> BoneEnds(const std::vector<Eigen::Vector3d>& joints) {
  std::vector<Eigen::Vector3d> end(kNumJoints);
  const auto& j = joints;
  end[kPelvis] = j[kSpine1];
  end[kSpine1] = j[kSpine2];
  end[kSpine2] = j[kSpine3];
  end[kSpine3] = j[kNeck];
  end[kNeck] = j[kHead];
  end[kHead] = j[kHead] + Eigen::Vector3d(0.0, 0.155, 0.0);  // top of the skull
  for (int side = 0; side < 2; ++side) {
    const int hip = kLeftHip + side, knee = kLeftKnee + side, ankle = kLeftAnkle + side;
    const int foot = kLeftFoot + side, collar = kLeftCollar + side;
    const int shoulder = kLeftShoulder + side, elbow = kLeftElbow + side;
    const int wrist = kLeftWrist + side, hand = kLeftHand + side;
    end[hip] = j[knee];
    end[knee] = j[ankle];
    end[ankle] = j[foot];
    end[foot] = j[foot] + Eigen::Vector3d(0.0, -0.005, 0.065);  // toe tip
    end[collar] = j[shoulder];
    end[shoulder] = j[elbow];
    end[elbow] = j[wrist];
    end[wrist] = j[hand];
    const double outward = j[hand].x() > 0 ? 1.0 : -1.0;
    end[hand] = j[hand] + Eigen::Vector3d(outward * 0.09, 0.0, 0.0);  // fingertips
  }
  return end;
}

}  // namespace body_internal
}  // namespace smd
