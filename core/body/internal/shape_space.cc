#include "core/body/internal/shape_space.h"

#include <array>
#include <cmath>
#include <string>

#include "core/body/internal/procedural_skeleton.h"
#include "core/body/internal/symmetric_mesh.h"

namespace smd {
namespace body_internal {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// A bulge of `amplitude` metres per unit along the surface normal, falling off as a
// Gaussian with per-axis widths `sigma` (metres) around `center`; `pair` adds the
// mirrored bulge too.
struct Bump {
  Vector3d center, sigma;
  double amplitude;
  bool pair;
};

// One component: per joint, the linear part K_j of its bone's affine deformation per
// unit coefficient (x -> x + K_j (x - J_j) + T_j, T_j following from the ancestors),
// plus bumps.
struct Spec {
  ShapeComponent info;
  std::array<Matrix3d, kNumJoints> k;
  std::vector<Bump> bumps;
};

class SpecBuilder {
 public:
  SpecBuilder(const std::vector<Vector3d>& joints) {
    const std::vector<Vector3d> ends = BoneEnds(joints);
    for (int j = 0; j < kNumJoints; ++j) axis_[j] = (ends[j] - joints[j]).normalized();
  }
  Spec Start(std::string name, std::string description, float lo, float hi) {
    Spec s;
    s.info = {std::move(name), std::move(description), lo, hi};
    for (auto& m : s.k) m.setZero();
    return s;
  }
  // Each adds to joint j and, for a left joint, the same deformation mirrored to the
  // right one (bone axes are mirrored, and a diagonal K is its own mirror image).
  void Along(Spec* s, int j, double a) const { Each(j, [&](int i) { s->k[i] += a * Outer(i); }); }
  void Across(Spec* s, int j, double g) const {
    Each(j, [&](int i) { s->k[i] += g * (Matrix3d::Identity() - Outer(i)); });
  }
  void Uniform(Spec* s, int j, double g) const {
    Each(j, [&](int i) { s->k[i] += g * Matrix3d::Identity(); });
  }
  void Diagonal(Spec* s, int j, Vector3d d) const {
    Each(j, [&](int i) { s->k[i] += d.asDiagonal().toDenseMatrix(); });
  }

 private:
  template <typename F>
  void Each(int j, F f) const {
    f(j);
    if (JointMirror()[j] != j) f(JointMirror()[j]);
  }
  Matrix3d Outer(int i) const { return axis_[i] * axis_[i].transpose(); }
  std::array<Vector3d, kNumJoints> axis_;
};

// Joint groups, by their left (or central) member.
constexpr int kTorso[] = {kPelvis, kSpine1, kSpine2, kSpine3};
constexpr int kArm[] = {kLeftShoulder, kLeftElbow};
constexpr int kLeg[] = {kLeftHip, kLeftKnee};

std::vector<Spec> Components(const std::vector<Vector3d>& joints) {
  SpecBuilder b(joints);
  std::vector<Spec> out;
  // Stature is the template's 1.70 m plus 0.10 m per unit: a uniform scaling about the
  // ground point under the pelvis, so proportions are kept and the feet stay down.
  Spec s = b.Start("stature",
                   "overall height, 1.70 m + 0.10 m per unit: 1.45 m at -2.5, 2.05 m at 3.5 "
                   "(uniform scaling; combine with mass for build)",
                   -2.5f, 3.5f);
  for (int j = 0; j < kNumJoints; ++j) {
    if (JointMirror()[j] >= j) b.Uniform(&s, j, 0.10 / 1.70);  // Uniform covers the pair
  }
  out.push_back(s);

  s = b.Start("mass",
              "body mass and girth: limbs, torso and neck thicken about their bones, plus "
              "a rounder belly; -2 very slender, +3 heavy",
              -2.0f, 3.0f);
  for (int j : kTorso) b.Across(&s, j, 0.085);
  b.Across(&s, kLeftHip, 0.10);
  b.Across(&s, kLeftKnee, 0.085);  // close to the thigh's, so the knee shows no band
  b.Across(&s, kLeftAnkle, 0.02);
  b.Across(&s, kLeftCollar, 0.06);
  for (int j : kArm) b.Across(&s, j, 0.09);
  b.Across(&s, kLeftWrist, 0.03);
  b.Across(&s, kNeck, 0.07);
  b.Uniform(&s, kHead, 0.01);
  s.bumps.push_back({{0.0, 1.03, 0.10}, {0.14, 0.13, 0.09}, 0.012, false});
  s.bumps.push_back({{0.07, 0.86, -0.11}, {0.07, 0.08, 0.06}, 0.005, true});
  out.push_back(s);

  s = b.Start("shoulder_width",
              "shoulder breadth: the collar bones lengthen (+1.7 cm per side per unit) and "
              "the upper chest widens",
              -2.0f, 2.0f);
  b.Along(&s, kLeftCollar, 0.15);
  b.Diagonal(&s, kSpine3, {0.04, 0.0, 0.0});
  out.push_back(s);

  s = b.Start("hip_width", "pelvis breadth: hips and hip joints move apart (-2 narrow, +2 wide)",
              -2.0f, 2.0f);
  b.Diagonal(&s, kPelvis, {0.09, 0.0, 0.0});
  b.Across(&s, kLeftHip, 0.03);
  out.push_back(s);

  s = b.Start("leg_length",
              "limb-to-torso proportion: legs 5% longer and the trunk shorter per unit at "
              "about constant stature (-2 long trunk, +2 long legs)",
              -2.0f, 2.0f);
  for (int j : kLeg) b.Along(&s, j, 0.05);
  for (int j : {kSpine1, kSpine2, kSpine3}) b.Diagonal(&s, j, {0.0, -0.095, 0.0});
  out.push_back(s);

  s = b.Start("arm_length", "arm length relative to the body: upper arm and forearm 6% per unit",
              -2.0f, 2.0f);
  for (int j : kArm) b.Along(&s, j, 0.06);
  b.Along(&s, kLeftWrist, 0.03);
  out.push_back(s);

  s = b.Start("sex",
              "sex-typical build: -1 masculine (broad shoulders, flat chest, straight waist), "
              "+1.5 feminine (breasts, narrow waist, wide hips, narrower shoulders)",
              -1.0f, 1.5f);
  s.bumps.push_back({{0.075, 1.285, 0.10}, {0.055, 0.055, 0.06}, 0.018, true});
  s.bumps.push_back({{0.07, 0.87, -0.11}, {0.07, 0.08, 0.06}, 0.008, true});
  b.Diagonal(&s, kPelvis, {0.06, 0.0, 0.0});
  b.Diagonal(&s, kSpine1, {-0.06, 0.0, -0.02});
  b.Along(&s, kLeftCollar, -0.12);
  b.Diagonal(&s, kSpine3, {-0.03, 0.0, 0.0});
  for (int j : kArm) b.Across(&s, j, -0.06);
  b.Across(&s, kNeck, -0.08);
  out.push_back(s);

  s = b.Start("head_size", "head size: 6% per unit about the head joint", -2.0f, 2.0f);
  b.Uniform(&s, kHead, 0.06);
  out.push_back(s);

  s = b.Start("muscularity",
              "muscle: thicker shoulders, arms, thighs, trapezius and neck, deeper chest "
              "and a slimmer waist (-2 untrained, +2 athletic)",
              -2.0f, 2.0f);
  for (int j : kArm) b.Across(&s, j, 0.07);
  b.Across(&s, kLeftCollar, 0.08);
  b.Across(&s, kLeftHip, 0.05);
  b.Across(&s, kLeftKnee, 0.05);
  b.Across(&s, kNeck, 0.06);
  b.Diagonal(&s, kSpine3, {0.03, 0.0, 0.04});
  b.Diagonal(&s, kSpine1, {-0.03, 0.0, -0.02});
  s.bumps.push_back({{0.07, 1.31, 0.11}, {0.06, 0.05, 0.06}, 0.006, true});
  out.push_back(s);

  s = b.Start("belly", "belly: the abdomen bulges forward, 2.5 cm per unit", -0.5f, 3.0f);
  s.bumps.push_back({{0.0, 1.02, 0.10}, {0.13, 0.12, 0.09}, 0.025, false});
  out.push_back(s);

  s = b.Start("hand_size", "hand size: 8% per unit about the wrist", -2.0f, 2.0f);
  b.Uniform(&s, kLeftWrist, 0.08);
  b.Uniform(&s, kLeftHand, 0.08);
  out.push_back(s);

  s = b.Start("foot_size", "foot size: 7% per unit about the ankle", -2.0f, 2.0f);
  b.Uniform(&s, kLeftAnkle, 0.07);
  b.Uniform(&s, kLeftFoot, 0.07);
  out.push_back(s);
  return out;
}

double BumpWeight(const Bump& bump, const Vector3d& p) {
  auto one = [&](const Vector3d& c) {
    return std::exp(-(p - c).cwiseQuotient(bump.sigma).squaredNorm());
  };
  return one(bump.center) + (bump.pair ? one(ReflectX(bump.center)) : 0.0);
}

}  // namespace

ShapeSpace BuildShapeSpace(const BodyMesh& mesh, const Eigen::MatrixXd& weights,
                           const std::vector<Vector3d>& joints) {
  const std::vector<Spec> specs = Components(joints);
  const int n = static_cast<int>(mesh.positions.size());
  const std::vector<Vector3d> normals = VertexNormals(mesh.positions, mesh.faces);
  const std::vector<int>& parents = JointParents();
  int lowest = 0;
  for (int v = 1; v < n; ++v) {
    if (mesh.positions[v].y() < mesh.positions[lowest].y()) lowest = v;
  }
  ShapeSpace out;
  out.shapedirs.resize(3 * n, static_cast<Eigen::Index>(specs.size()));
  for (size_t c = 0; c < specs.size(); ++c) {
    const Spec& spec = specs[c];
    out.components.push_back(spec.info);
    // Joint translations: the root scales about the ground point below it; every other
    // joint is carried by its parent bone's deformation.
    std::array<Vector3d, kNumJoints> t;
    const Vector3d ground(joints[0].x(), 0.0, joints[0].z());
    t[0] = spec.k[0] * (joints[0] - ground);
    for (int j = 1; j < kNumJoints; ++j) {
      t[j] = t[parents[j]] + spec.k[parents[j]] * (joints[j] - joints[parents[j]]);
    }
    std::vector<Vector3d> d(static_cast<size_t>(n), Vector3d::Zero());
    for (int v = 0; v < n; ++v) {
      const Vector3d& p = mesh.positions[v];
      for (int j = 0; j < kNumJoints; ++j) {
        const double w = weights(v, j);
        if (w > 0) d[v] += w * (t[j] + spec.k[j] * (p - joints[j]));
      }
      for (const Bump& bump : spec.bumps) {
        d[v] += bump.amplitude * BumpWeight(bump, p) * normals[v];
      }
    }
    const double drop = d[lowest].y();  // keep the soles on the ground
    for (Vector3d& dv : d) dv.y() -= drop;
    MirrorFromCanonical(
        mesh.mirror, mesh.canonical, &d, [](const Vector3d& x) { return ReflectX(x); },
        [](const Vector3d& x) { return Vector3d(0.0, x.y(), x.z()); });
    for (int v = 0; v < n; ++v) out.shapedirs.block<3, 1>(3 * v, c) = d[v];
  }
  return out;
}

}  // namespace body_internal
}  // namespace smd
