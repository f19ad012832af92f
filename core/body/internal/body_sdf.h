// A smooth signed distance field of smd's neutral procedural body: tapered capsules,
// ellipsoids and rounded boxes, one set per body part, blended with a polynomial smooth
// minimum so that parts flow into each other (no visible capsule seams). Private to
// core/body; BuildProceduralBody meshes its zero level set.
//
//   const BodySdf sdf;
//   double d = sdf.Evaluate({0.0, 1.0, 0.0});   // < 0: inside the torso
//
// Units are metres, +Y up, facing +Z, left at +X; the soles rest on y = 0 and the crown
// is at about y = 1.70. The field is negative inside, roughly a Euclidean distance near
// the surface (the ellipsoid terms are first-order approximations), and exactly
// symmetric in the sense that every left part has a mirrored right part.
//
// Thread-compatible: const methods may be called concurrently.
#ifndef SMD_CORE_BODY_INTERNAL_BODY_SDF_H_
#define SMD_CORE_BODY_INTERNAL_BODY_SDF_H_

#include <array>
#include <vector>

#include <Eigen/Core>

#include "core/body/internal/procedural_skeleton.h"

namespace smd {
namespace body_internal {

class BodySdf {
 public:
  BodySdf();

  // The blended body field at `p`.
  double Evaluate(const Eigen::Vector3d& p) const;

  // Central-difference gradient of Evaluate, step `eps` metres.
  Eigen::Vector3d Gradient(const Eigen::Vector3d& p, double eps = 1e-4) const;

  // Unblended field of the parts that follow each joint (its bone's flesh): small where
  // `p` lies on or in that part, growing with the distance from it. Drives skinning.
  std::array<double, kNumJoints> PartFields(const Eigen::Vector3d& p) const;

 private:
  enum class Kind { kRoundCone, kEllipsoid, kRoundBox };
  struct Primitive {
    Kind kind;
    int joint;              // the joint whose bone this flesh follows
    Eigen::Vector3d a, b;   // cone: end centres; ellipsoid / box: a = centre
    double ra = 0, rb = 0;  // cone radii at a and b; box rounding in ra
    Eigen::Vector3d radii;  // ellipsoid semi-axes, box half extents
  };
  // Primitives smooth-unioned in order (member k = blend radius into the running union),
  // then the group into the body with `blend` metres.
  struct Group {
    std::vector<std::pair<int, double>> members;
    double blend = 0.03;
    bool flat_sole = false;  // cut the group at y = 0 (feet stand on the ground)
    Eigen::Vector3d box_min, box_max;  // bounds of the members, for a fast far-field
  };

  double PrimitiveField(const Primitive& q, const Eigen::Vector3d& p) const;
  double TorsoField(const Eigen::Vector3d& p) const;
  double GroupField(const Group& g, const Eigen::Vector3d& p) const;
  int Add(Primitive q);
  void AddLeftRight(const Primitive& left, int right_joint, Group* left_group,
                    Group* right_group, double blend);
  void FinishGroup(Group* g);

  std::vector<Primitive> primitives_;
  std::vector<Group> groups_;
};

// Polynomial smooth minimum: equals min(a, b) when |a - b| >= k, otherwise dips below
// it by at most k / 4, rounding the crease between two shapes over about k metres.
double SmoothMin(double a, double b, double k);
inline double SmoothMax(double a, double b, double k) { return -SmoothMin(-a, -b, k); }

}  // namespace body_internal
}  // namespace smd

#endif  // SMD_CORE_BODY_INTERNAL_BODY_SDF_H_
