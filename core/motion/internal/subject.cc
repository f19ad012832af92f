#include "core/motion/internal/subject.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace smd {
namespace motion_internal {

absl::StatusOr<Subject> MakeSubject(const BodyModel& body, const std::vector<float>& shape) {
  if (body.num_joints() != kJ) {
    return absl::InvalidArgumentError(absl::StrCat(
        "procedural motion needs SMPL's 24-joint skeleton, body '", body.id, "' has ",
        body.num_joints()));
  }
  if (static_cast<int>(shape.size()) > body.num_shape_components()) {
    return absl::InvalidArgumentError(absl::StrCat("shape has ", shape.size(),
                                                   " coefficients, body '", body.id,
                                                   "' has ", body.num_shape_components()));
  }
  Subject s;
  s.shape = shape;
  s.parents = body.parents;
  const int n = body.num_vertices();
  Eigen::MatrixXf shaped = body.v_template;  // [N, 3]
  if (!shape.empty()) {
    const Eigen::Map<const Eigen::VectorXf> beta(shape.data(), shape.size());
    const Eigen::VectorXf offsets = body.shapedirs.leftCols(shape.size()) * beta;  // [3N]
    for (int v = 0; v < n; ++v) shaped.row(v) += offsets.segment<3>(3 * v).transpose();
  }
  const Eigen::MatrixXf joints = body.j_regressor * shaped;  // [J, 3]
  for (int j = 0; j < kJ; ++j) s.rest[j] = joints.row(j).transpose();

  const float floor = shaped.col(1).minCoeff();
  s.floor = floor;
  s.stature = shaped.col(1).maxCoeff() - floor;
  // Enclosed volume by the divergence theorem over the closed template surface.
  double volume = 0;
  for (int f = 0; f < body.faces.rows(); ++f) {
    const Eigen::Vector3d a = shaped.row(body.faces(f, 0)).cast<double>();
    const Eigen::Vector3d b = shaped.row(body.faces(f, 1)).cast<double>();
    const Eigen::Vector3d c = shaped.row(body.faces(f, 2)).cast<double>();
    volume += a.dot(b.cross(c)) / 6.0;
  }
  s.mass_kg = static_cast<float>(std::abs(volume) * 1000.0);
  s.thigh = 0.5f * ((s.rest[kLKnee] - s.rest[kLHip]).norm() +
                    (s.rest[kRKnee] - s.rest[kRHip]).norm());
  s.shin = 0.5f * ((s.rest[kLAnkle] - s.rest[kLKnee]).norm() +
                   (s.rest[kRAnkle] - s.rest[kRKnee]).norm());
  s.leg_length = 0.5f * (s.rest[kLHip].y() + s.rest[kRHip].y()) - floor;
  s.ankle_height = 0.5f * (s.rest[kLAnkle].y() + s.rest[kRAnkle].y()) - floor;
  s.hip_half_width = 0.5f * std::abs(s.rest[kLHip].x() - s.rest[kRHip].x());
  s.arm_length = (s.rest[kLWrist] - s.rest[kLShoulder]).norm();
  for (size_t c = 0; c < body.shape_components.size() && c < shape.size(); ++c) {
    if (body.shape_components[c].name == "sex") s.sex = shape[c];
  }
  for (const ShapeComponent& c : body.shape_components) {
    if (c.name == "sex") s.has_sex_component = true;
  }
  if (!(s.stature > 0.5f) || !(s.thigh > 0.1f) || !(s.shin > 0.1f) || !(s.mass_kg > 1.0f)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "degenerate shaped body: stature ", s.stature, " m, thigh ", s.thigh, " m, shin ",
        s.shin, " m, mass ", s.mass_kg, " kg"));
  }
  // Muscles scale with cross-section (length^2), mass with length^3, so relative strength
  // per body weight falls as mass grows beyond what the leg length predicts. The factor is
  // the square root of that ratio: heavier bodies of the same size move slower, with
  // smaller amplitudes and lower jumps.
  const float expected_mass =
      kReferenceMass * std::pow(s.leg_length / kReferenceLegLength, 3.0f);
  s.mass_factor = std::clamp(std::sqrt(expected_mass / s.mass_kg), 0.6f, 1.3f);
  return s;
}

FrameWorld ForwardKinematics(const Subject& subject, const FramePose& pose) {
  FrameWorld w;
  w.global[0] = pose.local[0];
  w.position[0] = pose.pelvis;
  for (int j = 1; j < kJ; ++j) {
    const int p = subject.parents[j];
    w.global[j] = w.global[p] * pose.local[j];
    w.position[j] = w.position[p] + w.global[p] * (subject.rest[j] - subject.rest[p]);
  }
  return w;
}

FramePose StandingPose(const Subject& subject) {
  FramePose pose;
  for (auto& q : pose.local) q.setIdentity();
  // Arms from the T-pose's +-X down towards -Y (about Z; left -Z, right +Z), slightly
  // away from the thighs, elbows a little flexed (left -Y, right +Y).
  pose.local[kLShoulder] = Eigen::Quaternionf(Eigen::AngleAxisf(-1.25f, Eigen::Vector3f::UnitZ()));
  pose.local[kRShoulder] = Eigen::Quaternionf(Eigen::AngleAxisf(1.25f, Eigen::Vector3f::UnitZ()));
  pose.local[kLElbow] = Eigen::Quaternionf(Eigen::AngleAxisf(-0.15f, Eigen::Vector3f::UnitY()));
  pose.local[kRElbow] = Eigen::Quaternionf(Eigen::AngleAxisf(0.15f, Eigen::Vector3f::UnitY()));
  pose.pelvis = subject.rest[kPelvis] - Eigen::Vector3f(0, subject.floor, 0);
  return pose;
}

}  // namespace motion_internal
}  // namespace smd
