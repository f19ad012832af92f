#include "core/body/poses.h"

#include <cmath>
#include <random>

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

// 43 degrees: the middle of the 40-45 degree range scanning and rigging A-poses use.
constexpr float kAPoseShoulderDrop = 0.75f;

constexpr int kLeftShoulder = 16;
constexpr int kRightShoulder = 17;

// Limits of the centre and left joints, radians; the right side is mirrored from these.
// Signs follow from the axes: +X rotation swings a hanging segment backwards (so knee
// flexion is +X and hip flexion -X) and tips the spine forwards; for the left arm,
// pointing +X, -Z lowers it and -Y swings it forwards (elbow flexion).
struct LimitRow {
  int joint;
  float min_x, max_x, min_y, max_y, min_z, max_z;
};
constexpr LimitRow kCentreAndLeftLimits[] = {
    {0, -0.20f, 0.20f, -0.60f, 0.60f, -0.15f, 0.15f},   // pelvis (global orientation)
    {1, -1.20f, 0.30f, -0.30f, 0.30f, -0.10f, 0.60f},   // left_hip: flexion, twist, abduction
    {3, -0.15f, 0.35f, -0.25f, 0.25f, -0.15f, 0.15f},   // spine1
    {4, 0.00f, 1.60f, -0.05f, 0.05f, -0.05f, 0.05f},    // left_knee: bends backwards only
    {6, -0.10f, 0.25f, -0.20f, 0.20f, -0.10f, 0.10f},   // spine2
    {7, -0.40f, 0.40f, -0.20f, 0.20f, -0.20f, 0.20f},   // left_ankle
    {9, -0.10f, 0.25f, -0.20f, 0.20f, -0.10f, 0.10f},   // spine3
    {10, -0.20f, 0.20f, -0.05f, 0.05f, -0.05f, 0.05f},  // left_foot
    {12, -0.30f, 0.40f, -0.40f, 0.40f, -0.20f, 0.20f},  // neck
    {13, -0.10f, 0.10f, -0.15f, 0.15f, -0.20f, 0.10f},  // left_collar
    {15, -0.30f, 0.30f, -0.40f, 0.40f, -0.20f, 0.20f},  // head
    {16, -0.50f, 0.50f, -0.90f, 0.40f, -1.30f, 0.50f},  // left_shoulder
    {18, -0.50f, 0.50f, -2.00f, 0.00f, -0.05f, 0.05f},  // left_elbow: bends forwards only
    {20, -0.40f, 0.40f, -0.30f, 0.30f, -0.50f, 0.50f},  // left_wrist
    {22, -0.20f, 0.20f, -0.20f, 0.20f, -0.20f, 0.20f},  // left_hand
};

std::array<JointLimit, kSmplNumJoints> MakeLimits() {
  std::array<JointLimit, kSmplNumJoints> limits;
  const std::array<int, kSmplNumJoints>& mirror = SmplJointMirror();
  for (const LimitRow& row : kCentreAndLeftLimits) {
    const JointLimit left{{row.min_x, row.min_y, row.min_z}, {row.max_x, row.max_y, row.max_z}};
    limits[row.joint] = left;
    // Reflection x -> -x maps an axis-angle (x, y, z) to (x, -y, -z).
    limits[mirror[row.joint]] = JointLimit{{row.min_x, -row.max_y, -row.max_z},
                                           {row.max_x, -row.min_y, -row.min_z}};
  }
  return limits;
}

absl::Status Invalid(absl::string_view source, absl::string_view message) {
  return absl::InvalidArgumentError(absl::StrCat(source, ": ", message));
}

// Reads a JSON array of 3 finite numbers named `field`.
absl::StatusOr<Eigen::Vector3f> ParseVector3(const nlohmann::json& value, absl::string_view source,
                                             absl::string_view field) {
  if (!value.is_array() || value.size() != 3) {
    return Invalid(source, absl::StrCat("field '", field, "' must be [x, y, z], got ",
                                        value.dump()));
  }
  Eigen::Vector3f out;
  for (int c = 0; c < 3; ++c) {
    if (!value[c].is_number() || !std::isfinite(value[c].get<double>())) {
      return Invalid(source, absl::StrCat("field '", field, "' component ", c,
                                          " is not a finite number: ", value[c].dump()));
    }
    out(c) = value[c].get<float>();
  }
  return out;
}

}  // namespace

const std::array<const char*, kSmplNumJoints>& SmplJointNames() {
  static const std::array<const char*, kSmplNumJoints> names = {
      "pelvis",        "left_hip",       "right_hip",    "spine1",      "left_knee",
      "right_knee",    "spine2",         "left_ankle",   "right_ankle", "spine3",
      "left_foot",     "right_foot",     "neck",         "left_collar", "right_collar",
      "head",          "left_shoulder",  "right_shoulder", "left_elbow", "right_elbow",
      "left_wrist",    "right_wrist",    "left_hand",    "right_hand"};
  return names;
}

const std::array<int, kSmplNumJoints>& SmplJointMirror() {
  static const std::array<int, kSmplNumJoints> mirror = {
      0, 2, 1, 3, 5, 4, 6, 8, 7, 9, 11, 10, 12, 14, 13, 15, 17, 16, 19, 18, 21, 20, 23, 22};
  return mirror;
}

const std::array<JointLimit, kSmplNumJoints>& SmplJointLimits() {
  static const std::array<JointLimit, kSmplNumJoints> limits = MakeLimits();
  return limits;
}

BodyPose TPose(int num_joints) {
  BodyPose pose;
  pose.rotations = JointRotations::Zero(num_joints, 3);
  return pose;
}

BodyPose APose() {
  BodyPose pose = TPose();
  pose.rotations(kLeftShoulder, 2) = -kAPoseShoulderDrop;  // +X arm down towards -Y
  pose.rotations(kRightShoulder, 2) = kAPoseShoulderDrop;  // -X arm down towards -Y
  return pose;
}

BodyPose RandomPose(uint32_t seed) {
  std::mt19937 rng(seed);
  BodyPose pose = TPose();
  const std::array<JointLimit, kSmplNumJoints>& limits = SmplJointLimits();
  for (int j = 0; j < kSmplNumJoints; ++j) {
    for (int c = 0; c < 3; ++c) {
      // 24 random bits -> [0, 1) exactly representable in float, the same everywhere.
      const float u = static_cast<float>(rng() >> 8) * (1.0f / 16777216.0f);
      pose.rotations(j, c) = limits[j].min(c) + u * (limits[j].max(c) - limits[j].min(c));
    }
  }
  return pose;
}

absl::StatusOr<BodyPose> ParsePose(absl::string_view json_text, absl::string_view source,
                                   int num_joints) {
  const nlohmann::json doc = nlohmann::json::parse(json_text.begin(), json_text.end(), nullptr,
                                                   /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object()) {
    return Invalid(source, "not a JSON object (expected {\"pose\": [[x, y, z], ...]})");
  }
  const auto pose_it = doc.find("pose");
  if (pose_it == doc.end()) return Invalid(source, "missing field 'pose'");
  if (!pose_it->is_array() || static_cast<int>(pose_it->size()) != num_joints) {
    return Invalid(source, absl::StrCat("field 'pose' must be a list of ", num_joints,
                                        " [x, y, z] axis-angle rotations, got ",
                                        pose_it->is_array()
                                            ? absl::StrCat(pose_it->size(), " entries")
                                            : std::string(pose_it->type_name())));
  }
  BodyPose pose = TPose(num_joints);
  for (int j = 0; j < num_joints; ++j) {
    SMD_ASSIGN_OR_RETURN(const Eigen::Vector3f r,
                         ParseVector3((*pose_it)[j], source, absl::StrCat("pose[", j, "]")));
    pose.rotations.row(j) = r.transpose();
  }
  if (const auto t = doc.find("translation"); t != doc.end()) {
    SMD_ASSIGN_OR_RETURN(pose.translation, ParseVector3(*t, source, "translation"));
  }
  return pose;
}

absl::StatusOr<BodyPose> ReadPoseFile(const std::string& path, int num_joints) {
  SMD_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return ParsePose(text, path, num_joints);
}

}  // namespace smd
