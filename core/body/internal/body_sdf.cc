#include "core/body/internal/body_sdf.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace smd {
namespace body_internal {
namespace {

using Eigen::Vector3d;

// Torso cross-sections, bottom to top: height y, half-width rx, half-depth rz and the
// depth of the centre zc (metres). Drawn from average adult proportions for 1.70 m:
// hips 0.34 m wide at the trochanters, waist 0.28 m, chest 0.33 m.
struct TorsoSection {
  double y, rx, rz, zc;
};
constexpr TorsoSection kTorso[] = {
    {0.80, 0.140, 0.085, -0.015}, {0.86, 0.165, 0.100, -0.015},
    {0.92, 0.172, 0.105, -0.012}, {0.98, 0.160, 0.100, -0.005},
    {1.04, 0.142, 0.095, 0.000},  {1.10, 0.140, 0.097, 0.003},
    {1.17, 0.148, 0.104, 0.003},  {1.24, 0.158, 0.112, 0.000},
    {1.31, 0.165, 0.113, -0.005}, {1.37, 0.168, 0.104, -0.012},
    {1.42, 0.150, 0.085, -0.018}, {1.46, 0.085, 0.062, -0.022},
};
constexpr int kNumTorso = sizeof(kTorso) / sizeof(kTorso[0]);
constexpr double kTorsoBottom = 0.79;  // crotch height
constexpr double kTorsoTop = 1.47;     // base of the neck

// Which joint's bone carries each slice of the torso: [lo, hi) in y.
struct TorsoSlab {
  int joint;
  double lo, hi;
};
constexpr TorsoSlab kTorsoSlabs[] = {
    {kPelvis, -1e9, 1.02}, {kSpine1, 1.02, 1.14}, {kSpine2, 1.14, 1.26}, {kSpine3, 1.26, 1e9}};

// Catmull-Rom interpolation of the section table (C1, passes through every row), with
// the end rows held constant beyond the table.
TorsoSection InterpolateTorso(double y) {
  if (y <= kTorso[0].y) return kTorso[0];
  if (y >= kTorso[kNumTorso - 1].y) return kTorso[kNumTorso - 1];
  int i = 0;
  while (kTorso[i + 1].y < y) ++i;
  const TorsoSection& p1 = kTorso[i];
  const TorsoSection& p2 = kTorso[i + 1];
  const TorsoSection& p0 = kTorso[std::max(i - 1, 0)];
  const TorsoSection& p3 = kTorso[std::min(i + 2, kNumTorso - 1)];
  const double t = (y - p1.y) / (p2.y - p1.y);
  auto cr = [t](double a, double b, double c, double d) {
    return 0.5 * ((2 * b) + (-a + c) * t + (2 * a - 5 * b + 4 * c - d) * t * t +
                  (-a + 3 * b - 3 * c + d) * t * t * t);
  };
  return {y, cr(p0.rx, p1.rx, p2.rx, p3.rx), cr(p0.rz, p1.rz, p2.rz, p3.rz),
          cr(p0.zc, p1.zc, p2.zc, p3.zc)};
}

// First-order distance to an ellipse (or ellipsoid): value / gradient of the implicit
// function, exact on the surface and well behaved away from the centre.
double EllipsoidDistance(const Vector3d& d, const Vector3d& r) {
  const double k0 = d.cwiseQuotient(r).norm();
  const double k1 = d.cwiseQuotient(r.cwiseProduct(r)).norm();
  if (k1 < 1e-12) return -r.minCoeff();
  return k0 * (k0 - 1.0) / k1;
}

double RoundConeDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b, double ra,
                         double rb) {
  const Vector3d ba = b - a;
  const double l = ba.norm();
  const Vector3d u = ba / l;
  const Vector3d pa = p - a;
  const double t = pa.dot(u);
  const double q = (pa - t * u).norm();
  // The cone's side is the common tangent of the two end spheres, tilted by theta.
  const double sin_t = (ra - rb) / l;
  const double cos_t = std::sqrt(std::max(0.0, 1.0 - sin_t * sin_t));
  const double s = t * cos_t - q * sin_t;  // position of the foot along the side line
  if (s < 0) return pa.norm() - ra;
  if (s > l * cos_t) return (p - b).norm() - rb;
  return t * sin_t + q * cos_t - ra;
}

double RoundBoxDistance(const Vector3d& d, const Vector3d& half, double rounding) {
  const Vector3d q = d.cwiseAbs() - (half - Vector3d::Constant(rounding));
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - rounding;
}

double BoxDistance(const Vector3d& p, const Vector3d& lo, const Vector3d& hi) {
  const Vector3d outside = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
  return outside.norm();
}

}  // namespace

double SmoothMin(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

double BodySdf::TorsoField(const Vector3d& p) const {
  const TorsoSection s = InterpolateTorso(p.y());
  const Vector3d d(p.x(), 0.0, p.z() - s.zc);
  double f = EllipsoidDistance(d, Vector3d(s.rx, 1.0, s.rz));
  // Rounded caps: the crotch below, the base of the neck above.
  f = SmoothMax(f, kTorsoBottom - p.y(), /*k=*/0.05);
  f = SmoothMax(f, p.y() - kTorsoTop, /*k=*/0.04);
  return f;
}

double BodySdf::PrimitiveField(const Primitive& q, const Vector3d& p) const {
  switch (q.kind) {
    case Kind::kRoundCone:
      return RoundConeDistance(p, q.a, q.b, q.ra, q.rb);
    case Kind::kEllipsoid:
      return EllipsoidDistance(p - q.a, q.radii);
    case Kind::kRoundBox:
      return RoundBoxDistance(p - q.a, q.radii, q.ra);
  }
  return std::numeric_limits<double>::infinity();
}

int BodySdf::Add(Primitive q) {
  primitives_.push_back(q);
  return static_cast<int>(primitives_.size()) - 1;
}

void BodySdf::AddLeftRight(const Primitive& left, int right_joint, Group* left_group,
                           Group* right_group, double blend) {
  Primitive right = left;
  right.joint = right_joint;
  right.a = ReflectX(left.a);
  right.b = ReflectX(left.b);
  left_group->members.push_back({Add(left), blend});
  right_group->members.push_back({Add(right), blend});
}

void BodySdf::FinishGroup(Group* g) {
  g->box_min = Vector3d::Constant(1e9);
  g->box_max = Vector3d::Constant(-1e9);
  for (const auto& [index, blend] : g->members) {
    const Primitive& q = primitives_[index];
    Vector3d lo, hi;
    if (q.kind == Kind::kRoundCone) {
      const double r = std::max(q.ra, q.rb);
      lo = q.a.cwiseMin(q.b) - Vector3d::Constant(r);
      hi = q.a.cwiseMax(q.b) + Vector3d::Constant(r);
    } else {
      lo = q.a - q.radii;
      hi = q.a + q.radii;
    }
    g->box_min = g->box_min.cwiseMin(lo);
    g->box_max = g->box_max.cwiseMax(hi);
  }
  groups_.push_back(*g);
}

BodySdf::BodySdf() {
  auto cone = [](int joint, Vector3d a, double ra, Vector3d b, double rb) {
    Primitive q{Kind::kRoundCone, joint, a, b, ra, rb, Vector3d::Zero()};
    return q;
  };
  auto ellipsoid = [](int joint, Vector3d c, Vector3d r) {
    Primitive q{Kind::kEllipsoid, joint, c, c, 0, 0, r};
    return q;
  };
  auto box = [](int joint, Vector3d c, Vector3d half, double rounding) {
    Primitive q{Kind::kRoundBox, joint, c, c, rounding, 0, half};
    return q;
  };

  // Torso extras blended into the loft (which TorsoField evaluates): belly, pectorals
  // and buttocks. The pairs' both halves live in the torso group.
  Group torso;
  torso.members.push_back({Add(ellipsoid(kSpine1, {0, 1.05, 0.035}, {0.12, 0.11, 0.07})), 0.04});
  AddLeftRight(ellipsoid(kSpine3, {0.070, 1.305, 0.060}, {0.080, 0.060, 0.060}), kSpine3, &torso,
               &torso, 0.03);
  AddLeftRight(ellipsoid(kPelvis, {0.068, 0.87, -0.055}, {0.085, 0.10, 0.075}), kPelvis, &torso,
               &torso, 0.04);
  torso.blend = 0.04;  // into the loft
  FinishGroup(&torso);

  Group leg_l, leg_r;
  leg_l.blend = leg_r.blend = 0.035;
  leg_l.flat_sole = leg_r.flat_sole = true;
  AddLeftRight(cone(kLeftHip, {0.090, 0.90, -0.005}, 0.078, {0.100, 0.49, 0.0}, 0.052),
               kRightHip, &leg_l, &leg_r, 0.0);
  AddLeftRight(ellipsoid(kLeftHip, {0.095, 0.69, 0.012}, {0.068, 0.19, 0.068}), kRightHip,
               &leg_l, &leg_r, 0.04);
  AddLeftRight(ellipsoid(kLeftKnee, {0.100, 0.49, 0.040}, {0.036, 0.040, 0.022}), kRightKnee,
               &leg_l, &leg_r, 0.02);
  AddLeftRight(cone(kLeftKnee, {0.100, 0.49, 0.0}, 0.050, {0.110, 0.09, -0.028}, 0.033),
               kRightKnee, &leg_l, &leg_r, 0.03);
  AddLeftRight(ellipsoid(kLeftKnee, {0.102, 0.36, -0.032}, {0.050, 0.12, 0.050}), kRightKnee,
               &leg_l, &leg_r, 0.04);
  AddLeftRight(ellipsoid(kLeftAnkle, {0.110, 0.085, -0.028}, {0.040, 0.035, 0.040}), kRightAnkle,
               &leg_l, &leg_r, 0.02);
  AddLeftRight(ellipsoid(kLeftAnkle, {0.110, 0.045, -0.045}, {0.036, 0.045, 0.045}), kRightAnkle,
               &leg_l, &leg_r, 0.025);
  AddLeftRight(ellipsoid(kLeftAnkle, {0.114, 0.045, 0.040}, {0.044, 0.042, 0.085}), kRightAnkle,
               &leg_l, &leg_r, 0.03);
  AddLeftRight(ellipsoid(kLeftFoot, {0.120, 0.025, 0.120}, {0.046, 0.025, 0.050}), kRightFoot,
               &leg_l, &leg_r, 0.025);
  FinishGroup(&leg_l);
  FinishGroup(&leg_r);

  Group trap_l, trap_r;
  trap_l.blend = trap_r.blend = 0.04;
  AddLeftRight(cone(kLeftCollar, {0.040, 1.455, -0.030}, 0.045, {0.160, 1.425, -0.025}, 0.040),
               kRightCollar, &trap_l, &trap_r, 0.0);
  FinishGroup(&trap_l);
  FinishGroup(&trap_r);

  Group arm_l, arm_r;
  arm_l.blend = arm_r.blend = 0.03;
  AddLeftRight(ellipsoid(kLeftShoulder, {0.190, 1.405, -0.020}, {0.065, 0.058, 0.058}),
               kRightShoulder, &arm_l, &arm_r, 0.0);
  AddLeftRight(cone(kLeftShoulder, {0.170, 1.40, -0.020}, 0.050, {0.450, 1.40, -0.025}, 0.039),
               kRightShoulder, &arm_l, &arm_r, 0.03);
  AddLeftRight(ellipsoid(kLeftShoulder, {0.310, 1.395, -0.020}, {0.110, 0.049, 0.050}),
               kRightShoulder, &arm_l, &arm_r, 0.03);
  AddLeftRight(cone(kLeftElbow, {0.450, 1.40, -0.025}, 0.039, {0.700, 1.40, -0.020}, 0.027),
               kRightElbow, &arm_l, &arm_r, 0.03);
  AddLeftRight(ellipsoid(kLeftElbow, {0.530, 1.40, -0.022}, {0.100, 0.040, 0.045}), kRightElbow,
               &arm_l, &arm_r, 0.03);
  // Mitten hand, palm down: palm, a thumb pointing forward, and the fingers as one block.
  AddLeftRight(box(kLeftWrist, {0.752, 1.40, -0.020}, {0.052, 0.016, 0.042}, 0.014), kRightWrist,
               &arm_l, &arm_r, 0.02);
  AddLeftRight(cone(kLeftWrist, {0.725, 1.393, 0.012}, 0.014, {0.785, 1.388, 0.062}, 0.011),
               kRightWrist, &arm_l, &arm_r, 0.012);
  AddLeftRight(box(kLeftHand, {0.842, 1.398, -0.020}, {0.042, 0.012, 0.038}, 0.011), kRightHand,
               &arm_l, &arm_r, 0.015);
  FinishGroup(&arm_l);
  FinishGroup(&arm_r);

  Group neck;
  neck.blend = 0.04;
  neck.members.push_back({Add(cone(kNeck, {0, 1.40, -0.025}, 0.056, {0, 1.56, -0.005}, 0.050)), 0});
  FinishGroup(&neck);

  Group head;
  head.blend = 0.025;
  head.members.push_back({Add(ellipsoid(kHead, {0, 1.585, 0.012}, {0.077, 0.115, 0.096})), 0});
  head.members.push_back({Add(ellipsoid(kHead, {0, 1.515, 0.040}, {0.056, 0.050, 0.055})), 0.03});
  head.members.push_back({Add(ellipsoid(kHead, {0, 1.572, 0.098}, {0.016, 0.026, 0.022})), 0.02});
  AddLeftRight(ellipsoid(kHead, {0.077, 1.580, 0.0}, {0.012, 0.030, 0.020}), kHead, &head, &head,
               0.008);
  FinishGroup(&head);
}

double BodySdf::GroupField(const Group& g, const Vector3d& p) const {
  // Far from every member the exact value does not matter (only its sign and that it
  // stays above every blend radius), so the distance to the bounds stands in.
  const double far = BoxDistance(p, g.box_min, g.box_max);
  if (far > 0.1) return far;
  double f = std::numeric_limits<double>::infinity();
  for (const auto& [index, blend] : g.members) {
    const double d = PrimitiveField(primitives_[index], p);
    f = std::isinf(f) ? d : SmoothMin(f, d, blend);
  }
  if (g.flat_sole) f = SmoothMax(f, -p.y(), /*k=*/0.01);
  return f;
}

double BodySdf::Evaluate(const Vector3d& p) const {
  double f = TorsoField(p);
  for (size_t i = 0; i < groups_.size(); ++i) {
    const double g = GroupField(groups_[i], p);
    f = SmoothMin(f, g, groups_[i].blend);
  }
  return f;
}

Vector3d BodySdf::Gradient(const Vector3d& p, double eps) const {
  Vector3d g;
  for (int a = 0; a < 3; ++a) {
    Vector3d lo = p, hi = p;
    lo[a] -= eps;
    hi[a] += eps;
    g[a] = (Evaluate(hi) - Evaluate(lo)) / (2 * eps);
  }
  return g;
}

std::array<double, kNumJoints> BodySdf::PartFields(const Vector3d& p) const {
  std::array<double, kNumJoints> out;
  out.fill(std::numeric_limits<double>::infinity());
  const double torso = TorsoField(p);
  for (const TorsoSlab& s : kTorsoSlabs) {
    out[s.joint] = std::max({torso, s.lo - p.y(), p.y() - s.hi});
  }
  for (const Primitive& q : primitives_) {
    out[q.joint] = std::min(out[q.joint], PrimitiveField(q, p));
  }
  return out;
}

}  // namespace body_internal
}  // namespace smd
