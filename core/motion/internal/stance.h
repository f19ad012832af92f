// Shared pieces of the standing actions: feet planted flat beside each other, leg reach
// limits for the pelvis height, arm poses, and a knot-based curve. Private to core/motion.
//
//   StanceFeet feet = MakeStanceFeet(subject, origin, yaw, /*spread=*/0);
//   PlantFeet(subject, feet, &pose);  // two-bone IK for both legs
#ifndef SMD_CORE_MOTION_INTERNAL_STANCE_H_
#define SMD_CORE_MOTION_INTERNAL_STANCE_H_

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/motion/internal/subject.h"

namespace smd {
namespace motion_internal {

// Both ankle targets (world, feet flat) and the feet's heading.
struct StanceFeet {
  Eigen::Vector3f ankle[2];  // left, right
  float yaw = 0;
};

// Feet under the hips of a body standing at ground point `origin` facing `yaw`, each
// moved `spread` metres further out, and the left one `stagger` metres forward.
StanceFeet MakeStanceFeet(const Subject& s, const Eigen::Vector3f& origin, float yaw,
                          float spread = 0, float stagger = 0);

// IK for both legs onto the flat feet, knees towards the feet's heading.
void PlantFeet(const Subject& s, const StanceFeet& feet, FramePose* pose);

// The foot of side k (0 left, 1 right) standing flat with its ankle at `flat_ankle`
// (world) and heading `yaw`, rolled by `pitch` (radians, + lifts the heel) about the ball
// of the foot on the ground: the ankle's new position and the foot's global rotation.
void RollFootAboutBall(const Subject& s, int k, const Eigen::Vector3f& flat_ankle, float yaw,
                       float pitch, Eigen::Vector3f* ankle, Eigen::Quaternionf* rotation);

// A heel-rise pitch (radians, in [0, max_pitch)) for lifting the ankle of side k by
// `rise` metres (>= 0), smooth in `rise`: about what RollFootAboutBall needs to lift the
// ankle that much, never more (so the ball stays on or just above the ground), and
// saturating smoothly at max_pitch when the rise is more than a roll can give.
float HeelRisePitch(const Subject& s, int k, float rise, float max_pitch);

// Highest pelvis height at which hip `hip` reaches `ankle` at `extension` of full reach,
// with the pelvis at `pelvis_xz` (its y ignored) rotated by `root`.
float ReachableHeight(const Subject& s, int hip, const Eigen::Vector3f& pelvis_xz,
                      const Eigen::Quaternionf& root, const Eigen::Vector3f& ankle,
                      float extension);

// Smooth minimum (log-sum-exp, width k metres) of x[0..n): never above the minimum.
float SmoothMin(const float* x, int n, float k);

// Shoulder and elbow rotations of one arm from four angles (radians), for side k
// (0 left, 1 right; the right side mirrored): `forward` swings the arm forwards about the
// shoulder's horizontal axis, `raise` lifts it in the frontal plane from hanging (0) to
// horizontal (1.25) and overhead (2.6), `twist` turns it about its length (negative:
// the elbow's bend lifts the forearm when the arm is out to the side), `elbow` flexion.
void SetArm(int k, float forward, float raise, float twist, float elbow, FramePose* pose);

// Piecewise cubic Hermite through knots (time s, value, velocity); held constant
// outside. Knots must be added in increasing time.
class KnotCurve {
 public:
  void Add(float t, float value, float velocity = 0) { knots_.push_back({t, value, velocity}); }
  float At(float t) const;
  bool empty() const { return knots_.empty(); }
  float end_time() const { return knots_.empty() ? 0 : knots_.back().t; }

 private:
  struct Knot {
    float t, value, velocity;
  };
  std::vector<Knot> knots_;
};

}  // namespace motion_internal
}  // namespace smd

#endif  // SMD_CORE_MOTION_INTERNAL_STANCE_H_
