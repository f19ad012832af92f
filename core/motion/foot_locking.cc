#include "core/motion/foot_locking.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/motion/foot_contact.h"
#include "core/motion/leg_ik.h"

namespace smd {
namespace {

// Which bone of a leg a joint moves with.
enum class Segment { kNone, kThigh, kShin, kFoot };

// Every joint belongs to the segment of its nearest ancestor (or itself) among the
// leg's hip, knee and ankle: the toes move with the foot. parents[j] < j.
std::vector<Segment> LegSegments(const std::vector<int>& parents, const LegRig::Leg& leg) {
  std::vector<Segment> s(parents.size(), Segment::kNone);
  for (size_t j = 0; j < parents.size(); ++j) {
    const int i = static_cast<int>(j);
    if (i == leg.ankle) {
      s[j] = Segment::kFoot;
    } else if (i == leg.knee) {
      s[j] = Segment::kShin;
    } else if (i == leg.hip) {
      s[j] = Segment::kThigh;
    } else if (parents[j] >= 0) {
      s[j] = s[parents[j]];
    }
  }
  return s;
}

// A vertex's skinning weight on each of a leg's three bones.
struct LegVertex {
  int v;
  float thigh, shin, foot;
};

std::vector<LegVertex> LegVertices(const Eigen::MatrixXf& weights, const std::vector<Segment>& segment) {
  std::vector<LegVertex> out;
  for (int v = 0; v < weights.rows(); ++v) {
    LegVertex lv{v, 0, 0, 0};
    for (int j = 0; j < weights.cols(); ++j) {
      if (segment[j] == Segment::kThigh) lv.thigh += weights(v, j);
      if (segment[j] == Segment::kShin) lv.shin += weights(v, j);
      if (segment[j] == Segment::kFoot) lv.foot += weights(v, j);
    }
    // A held foot keeps its orientation while the shin turns above it, so the shin's turn,
    // blended in by linear skinning, would tilt the sole by up to a centimetre. Vertices
    // mostly of the foot move with it alone; the hand-over from shin to foot happens
    // around the ankle, where the turn moves points least.
    const float t = std::clamp((lv.foot - 0.2f) / 0.4f, 0.0f, 1.0f);
    const float to_foot = lv.shin * t * t * (3 - 2 * t);  // smoothstep over foot weight 0.2-0.6
    lv.foot += to_foot;
    lv.shin -= to_foot;
    if (lv.thigh + lv.shin + lv.foot > 1e-6f) out.push_back(lv);
  }
  return out;
}

// The horizontal (x, z) correction of one foot in every frame: minus its summed sliding
// over each stance, about the stance's mean, faded in and out around it.
std::vector<Eigen::Vector2d> FootCorrections(const FootLockOptions& options, const MeshMotion::Rows& p,
                                             const std::vector<int>& sole, double fps,
                                             int* planted_steps) {
  const int F = static_cast<int>(p.rows());
  const double max_step = options.max_planted_speed / fps;
  std::vector<Eigen::Vector2d> step(std::max(F - 1, 0), Eigen::Vector2d::Zero());
  std::vector<bool> planted(step.size(), false);
  for (int f = 0; f + 1 < F; ++f) {
    Eigen::Vector2d d = Eigen::Vector2d::Zero();
    int touching = 0;
    for (int v : sole) {
      if (p(f, 3 * v + 1) > options.contact_height || p(f + 1, 3 * v + 1) > options.contact_height) continue;
      d += Eigen::Vector2d(p(f + 1, 3 * v) - p(f, 3 * v), p(f + 1, 3 * v + 2) - p(f, 3 * v + 2));
      ++touching;
    }
    if (touching < options.min_touching_vertices) continue;
    d /= touching;
    if (d.norm() > max_step) continue;  // swinging, not planted
    step[f] = d;
    planted[f] = true;
    ++*planted_steps;
  }

  std::vector<Eigen::Vector2d> correction(F, Eigen::Vector2d::Zero());
  std::vector<bool> in_stance(F, false);
  for (int f = 0; f + 1 < F;) {
    if (!planted[f]) {
      ++f;
      continue;
    }
    const int first = f;
    Eigen::Vector2d undo = Eigen::Vector2d::Zero(), sum = Eigen::Vector2d::Zero();
    correction[first] = undo;
    for (; f + 1 < F && planted[f]; ++f) {
      undo -= step[f];
      correction[f + 1] = undo;
      sum += undo;
    }
    const int last = f;  // the stance's frames are first..last
    const Eigen::Vector2d mean = sum / (last - first + 1);
    for (int g = first; g <= last; ++g) {
      correction[g] -= mean;
      in_stance[g] = true;
    }
  }

  // Swing frames take a linear fade of the nearest stance frames' corrections on either side.
  const int blend = std::max(0, static_cast<int>(std::lround(options.blend_seconds * fps)));
  std::vector<int> before(F, -1), after(F, -1);
  for (int f = 0, last = -1; f < F; ++f) {
    if (in_stance[f]) last = f;
    before[f] = last;
  }
  for (int f = F - 1, next = -1; f >= 0; --f) {
    if (in_stance[f]) next = f;
    after[f] = next;
  }
  std::vector<Eigen::Vector2d> out = correction;
  for (int f = 0; f < F; ++f) {
    if (in_stance[f]) continue;
    double wb = before[f] < 0 ? 0 : std::max(0.0, 1 - (f - before[f]) / (blend + 1.0));
    double wa = after[f] < 0 ? 0 : std::max(0.0, 1 - (after[f] - f) / (blend + 1.0));
    if (wb + wa > 1) {
      const double total = wb + wa;
      wb /= total;
      wa /= total;
    }
    if (wb > 0) out[f] += wb * correction[before[f]];
    if (wa > 0) out[f] += wa * correction[after[f]];
  }
  return out;
}

// The target, or where the ankle can get nearest to it at the same height if it is out
// of the leg's reach (a stretched leg pulls the foot along the floor, not off it).
// Returns false in that case.
bool LevelReach(const LegJoints& leg, Eigen::Vector3f* target) {
  const float reach = 0.998f * ((leg.knee - leg.hip).norm() + (leg.ankle - leg.knee).norm());
  const float dy = target->y() - leg.hip.y();
  Eigen::Vector2f across(target->x() - leg.hip.x(), target->z() - leg.hip.z());
  const float level = std::sqrt(std::max(0.0f, reach * reach - dy * dy));
  if (across.norm() <= level) return true;
  if (across.norm() > 1e-6f) across *= level / across.norm();
  target->x() = leg.hip.x() + across.x();
  target->z() = leg.hip.z() + across.y();
  return false;
}

Eigen::Vector3f Joint(const MeshMotion::Rows& joints, int f, int j) {
  return Eigen::Vector3f(joints(f, 3 * j), joints(f, 3 * j + 1), joints(f, 3 * j + 2));
}

}  // namespace

absl::StatusOr<LegRig> MakeLegRig(const std::vector<int>& parents,
                                  const std::vector<std::string>& joint_names,
                                  Eigen::MatrixXf weights,
                                  const std::vector<std::vector<int>>& feet) {
  const int J = static_cast<int>(parents.size());
  if (weights.rows() == 0 || weights.cols() != J) {
    return absl::InvalidArgumentError(absl::StrCat("leg rig: the skinning weights are [", weights.rows(),
                                                   ", ", weights.cols(), "], not [N, ", J, "]"));
  }
  if (feet.size() != 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("leg rig: ", feet.size(), " sole vertex sets, not 2 (left, right)"));
  }
  const BothFootJoints joints = FindFootJoints(joint_names, J);
  LegRig rig;
  const char* sides[2] = {"left", "right"};
  const int ankles[2] = {joints.left.ankle, joints.right.ankle};
  for (int side = 0; side < 2; ++side) {
    LegRig::Leg leg;
    leg.ankle = ankles[side];
    if (leg.ankle < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("leg rig: the skeleton has no ", sides[side], "_ankle joint"));
    }
    leg.knee = parents[leg.ankle];
    leg.hip = leg.knee >= 0 ? parents[leg.knee] : -1;
    if (leg.hip < 0) {
      return absl::InvalidArgumentError(absl::StrCat("leg rig: the ", sides[side],
                                                     " ankle has no knee and hip above it"));
    }
    for (int v : feet[side]) {
      if (v < 0 || v >= weights.rows()) {
        return absl::InvalidArgumentError(absl::StrCat("leg rig: ", sides[side], " sole vertex ", v,
                                                       " is outside [0, ", weights.rows(), ")"));
      }
    }
    leg.sole = feet[side];
    rig.legs.push_back(std::move(leg));
  }
  rig.weights = std::move(weights);
  return rig;
}

absl::StatusOr<FootLockReport> LockPlantedFeet(const FootLockOptions& options, const LegRig& rig,
                                               MeshMotion* motion) {
  const int F = motion->num_frames(), N = motion->num_vertices();
  const int J = static_cast<int>(rig.weights.cols());
  if (F == 0) return absl::InvalidArgumentError("foot locking: the motion has no frames");
  if (!(motion->fps > 0)) return absl::InvalidArgumentError("foot locking: fps must be positive");
  if (rig.weights.rows() != N || motion->joints.cols() != 3 * J ||
      static_cast<int>(motion->parents.size()) != J || motion->joints.rows() != F) {
    return absl::InvalidArgumentError(absl::StrCat(
        "foot locking: the rig is for ", rig.weights.rows(), " vertices and ", J,
        " joints, the motion has ", N, " vertices and ", motion->joints.cols() / 3, " joints over ",
        motion->joints.rows(), " of ", F, " frames, with ", motion->parents.size(), " parents"));
  }
  for (const LegRig::Leg& leg : rig.legs) {
    for (int j : {leg.hip, leg.knee, leg.ankle}) {
      if (j < 0 || j >= J) return absl::InvalidArgumentError("foot locking: a leg joint is out of range");
    }
    for (int v : leg.sole) {
      if (v < 0 || v >= N) return absl::InvalidArgumentError("foot locking: a sole vertex is out of range");
    }
  }

  const MeshMotion::Rows vertices = motion->vertices, joints = motion->joints;  // before
  FootLockReport report;
  double correction_sum = 0;
  int corrected_frames = 0;
  for (const LegRig::Leg& leg : rig.legs) {
    const std::vector<Segment> segment = LegSegments(motion->parents, leg);
    const std::vector<LegVertex> leg_vertices = LegVertices(rig.weights, segment);
    const std::vector<Eigen::Vector2d> correction =
        FootCorrections(options, vertices, leg.sole, motion->fps, &report.planted_steps);
    for (int f = 0; f < F; ++f) {
      if (correction[f].norm() < 1e-7) continue;
      correction_sum += correction[f].norm();
      ++corrected_frames;
      report.max_correction = std::max(report.max_correction, static_cast<float>(correction[f].norm()));
      const Eigen::Vector3f hip = Joint(joints, f, leg.hip), knee = Joint(joints, f, leg.knee),
                            ankle = Joint(joints, f, leg.ankle);
      // Knees bend forward: the body's forward is its left-to-right hip line turned about +Y.
      Eigen::Vector3f forward = Eigen::Vector3f::UnitZ();
      if (rig.legs.size() == 2) {
        const Eigen::Vector3f across = Joint(joints, f, rig.legs[0].hip) - Joint(joints, f, rig.legs[1].hip);
        if (across.cross(Eigen::Vector3f::UnitY()).norm() > 1e-6f) forward = across.cross(Eigen::Vector3f::UnitY());
      }
      Eigen::Vector3f target =
          ankle + Eigen::Vector3f(static_cast<float>(correction[f].x()), 0, static_cast<float>(correction[f].y()));
      const bool reachable = LevelReach({hip, knee, ankle}, &target);
      const LegSolution s = SolveLeg({hip, knee, ankle}, target, forward);
      if (!reachable || !s.reached) ++report.unreached_frames;
      const Eigen::Vector3f foot_shift = s.ankle - ankle;
      auto thigh = [&](const Eigen::Vector3f& x) -> Eigen::Vector3f { return hip + s.thigh * (x - hip); };
      auto shin = [&](const Eigen::Vector3f& x) -> Eigen::Vector3f { return s.knee + s.shin * (x - knee); };
      for (const LegVertex& lv : leg_vertices) {
        const Eigen::Vector3f x(vertices(f, 3 * lv.v), vertices(f, 3 * lv.v + 1), vertices(f, 3 * lv.v + 2));
        const Eigen::Vector3f delta =
            lv.thigh * (thigh(x) - x) + lv.shin * (shin(x) - x) + lv.foot * foot_shift;
        for (int a = 0; a < 3; ++a) motion->vertices(f, 3 * lv.v + a) += delta[a];
      }
      for (int j = 0; j < J; ++j) {
        if (segment[j] == Segment::kNone) continue;
        const Eigen::Vector3f x = Joint(joints, f, j);
        Eigen::Vector3f y = x;
        if (segment[j] == Segment::kThigh) y = thigh(x);
        if (segment[j] == Segment::kShin) y = shin(x);
        if (segment[j] == Segment::kFoot) y = x + foot_shift;
        for (int a = 0; a < 3; ++a) motion->joints(f, 3 * j + a) = y[a];
      }
    }
  }
  if (corrected_frames > 0) report.mean_correction = static_cast<float>(correction_sum / corrected_frames);
  return report;
}

}  // namespace smd
