#include "core/motion/internal/two_bone_ik.h"

#include <algorithm>
#include <cmath>

#include "core/motion/internal/curves.h"

namespace smd {
namespace motion_internal {
namespace {

struct LegGeometry {
  Eigen::Vector3f thigh, shin;  // rest bone vectors (hip->knee, knee->ankle)
  float c, r, phi;              // u.Rx(b)w = c + r cos(b - phi)
};

LegGeometry Geometry(const Subject& s, int hip) {
  const int knee = hip + 3, ankle = hip + 6;  // SMPL: hip 1/2, knee 4/5, ankle 7/8
  LegGeometry g;
  g.thigh = s.rest[knee] - s.rest[hip];
  g.shin = s.rest[ankle] - s.rest[knee];
  const Eigen::Vector3f& u = g.thigh;
  const Eigen::Vector3f& w = g.shin;
  const float a = u.y() * w.y() + u.z() * w.z();
  const float b = u.z() * w.y() - u.y() * w.z();
  g.c = u.x() * w.x();
  g.r = std::sqrt(a * a + b * b);
  g.phi = std::atan2(b, a);
  return g;
}

}  // namespace

float LegReach(const Subject& subject, int hip) {
  const LegGeometry g = Geometry(subject, hip);
  return std::sqrt(g.thigh.squaredNorm() + g.shin.squaredNorm() + 2 * (g.c + g.r));
}

float SolveLegIk(const Subject& subject, int hip, const Eigen::Vector3f& ankle_target,
                 const Eigen::Quaternionf& foot_rotation, const Eigen::Vector3f& pole,
                 FramePose* pose, float min_bend) {
  const int knee = hip + 3, ankle = hip + 6;
  const LegGeometry g = Geometry(subject, hip);
  const Eigen::Quaternionf& root = pose->local[kPelvis];
  const Eigen::Vector3f hip_world =
      pose->pelvis + root * (subject.rest[hip] - subject.rest[kPelvis]);
  Eigen::Vector3f d = ankle_target - hip_world;
  const float distance = d.norm();
  const float lsq = g.thigh.squaredNorm() + g.shin.squaredNorm();
  // |u + Rx(b) w|^2 = lsq + 2 (c + r cos(b - phi)); solve for the flexion b.
  const float k = std::clamp((0.5f * (distance * distance - lsq) - g.c) / g.r, -1.0f, 1.0f);
  const float bend = std::clamp(std::max(g.phi + std::acos(k), min_bend), 0.0f, 2.4f);
  const Eigen::Quaternionf knee_q = RotX(bend);
  const Eigen::Vector3f leg_local = g.thigh + knee_q * g.shin;  // hip -> ankle, hip frame
  const Eigen::Vector3f dir = distance > 1e-6f ? Eigen::Vector3f(d / distance)
                                               : Eigen::Vector3f(-Eigen::Vector3f::UnitY());
  // Swing the leg onto the target direction, then twist it about that direction so the
  // kneecap (the body's forward axis +Z carried along) faces the pole.
  const Eigen::Quaternionf swing = Eigen::Quaternionf::FromTwoVectors(leg_local, dir);
  Eigen::Vector3f front = swing * Eigen::Vector3f::UnitZ();
  front -= dir * dir.dot(front);
  Eigen::Vector3f want = pole - dir * dir.dot(pole);
  float twist = 0;
  if (front.norm() > 1e-6f && want.norm() > 1e-6f) {
    twist = std::atan2(dir.dot(front.cross(want)), front.dot(want));
  }
  const Eigen::Quaternionf hip_global = Eigen::Quaternionf(Eigen::AngleAxisf(twist, dir)) * swing;
  pose->local[hip] = (root.conjugate() * hip_global).normalized();
  pose->local[knee] = knee_q;
  pose->local[ankle] = ((hip_global * knee_q).conjugate() * foot_rotation).normalized();
  const Eigen::Vector3f reached = hip_world + hip_global * leg_local;
  return (reached - ankle_target).norm();
}

}  // namespace motion_internal
}  // namespace smd
