// The subject of a procedural clip: its rest skeleton (regressed from the shaped
// template), the body measures that drive shape-dependent dynamics, and forward
// kinematics on that skeleton. Private to core/motion.
//
//   SMD_ASSIGN_OR_RETURN(Subject s, MakeSubject(body, shape));
//   s.leg_length;  // metres, hip joint to the ground
//   s.mass_kg;     // mesh volume x 1000 kg/m^3
#ifndef SMD_CORE_MOTION_INTERNAL_SUBJECT_H_
#define SMD_CORE_MOTION_INTERNAL_SUBJECT_H_

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "absl/status/statusor.h"
#include "core/body/body_model.h"

namespace smd {
namespace motion_internal {

inline constexpr int kJ = 24;  // SMPL's joint count, the only skeleton supported here

// SMPL joint ids used by the generators.
enum Joint : int {
  kPelvis = 0, kLHip, kRHip, kSpine1, kLKnee, kRKnee, kSpine2, kLAnkle, kRAnkle, kSpine3,
  kLFoot, kRFoot, kNeck, kLCollar, kRCollar, kHead, kLShoulder, kRShoulder, kLElbow,
  kRElbow, kLWrist, kRWrist, kLHand, kRHand
};

// Reference adult used to normalise the dynamics (the procedural body at zero shape is
// close to these).
inline constexpr float kReferenceLegLength = 0.85f;  // m, hip joint height
inline constexpr float kReferenceMass = 70.0f;        // kg

struct Subject {
  std::vector<float> shape;               // [S] the coefficients given
  std::array<Eigen::Vector3f, kJ> rest;   // rest (T-pose) joint positions, metres
  std::vector<int> parents;               // [24]
  float floor = 0;          // y of the lowest shaped-template vertex (about 0)
  float stature = 0;        // m, crown to sole of the shaped template
  float mass_kg = 0;        // kg: enclosed volume x 1000 kg/m^3 (body density ~ water)
  float leg_length = 0;     // m: mean hip joint height above the soles
  float thigh = 0, shin = 0;  // m: hip-knee and knee-ankle distances
  float ankle_height = 0;   // m: ankle joint above the lowest foot vertex at rest
  float hip_half_width = 0;  // m: |x| of the hip joints
  float arm_length = 0;     // m: shoulder to wrist
  float sex = 0;            // the "sex" shape coefficient if the body has one, else 0
  bool has_sex_component = false;
  // Dimensionless factors derived from the measures above (see subject.cc).
  float mass_factor = 1;    // (reference mass / mass)^0.5 scaled to leg length, in [0.6, 1.3]
};

// Builds the subject. INVALID_ARGUMENT if the body does not have 24 joints, `shape` has
// more components than the body, or the shaped template is degenerate.
absl::StatusOr<Subject> MakeSubject(const BodyModel& body, const std::vector<float>& shape);

// One frame of a skeleton pose: local rotations (joint 0 global) and the world position
// of joint 0.
struct FramePose {
  std::array<Eigen::Quaternionf, kJ> local;
  Eigen::Vector3f pelvis = Eigen::Vector3f::Zero();
};

// Forward kinematics: global rotations and world joint positions of `pose`.
struct FrameWorld {
  std::array<Eigen::Quaternionf, kJ> global;
  std::array<Eigen::Vector3f, kJ> position;
};
FrameWorld ForwardKinematics(const Subject& subject, const FramePose& pose);

// A standing pose: identity legs and spine, arms lowered to the sides (shoulders about
// 72 degrees down, elbows slightly bent), the pelvis at its rest height.
FramePose StandingPose(const Subject& subject);

}  // namespace motion_internal
}  // namespace smd

#endif  // SMD_CORE_MOTION_INTERNAL_SUBJECT_H_
