// Holding planted feet still: removes the horizontal sliding of feet that are on the
// ground ("foot skating") from a world-space mesh motion by bending the legs, so that
// the body keeps the travel the model gave it while each stance foot stays where it is.
//
//   SMD_RETURN_IF_ERROR(GroundMeshMotion({}, &motion).status());  // heights first
//   SMD_ASSIGN_OR_RETURN(LegRig rig, MakeLegRig(parents, joint_names, weights, feet));
//   SMD_ASSIGN_OR_RETURN(FootLockReport r, LockPlantedFeet({}, rig, &motion));
//
// Between two frames, a foot is planted when enough of its sole vertices are within
// contact_height of the ground in both frames and their mean horizontal displacement is
// below max_planted_speed (faster is a swing foot brushing the floor). Each run of
// planted frame pairs is one stance: the foot's sliding over it is summed up, and the
// foot is moved against it, about the stance's mean position (so that no frame moves far).
// The correction fades in and out over blend_seconds of the neighbouring swing frames.
// A correction moves the foot rigidly (the ankle and the joints below it: the foot keeps
// its orientation); the thigh and shin follow by two-bone IK (core/motion/leg_ik.h) and the mesh by the
// body's skinning weights. Heights are not changed (apply it after grounding) and the
// rest of the body, root included, is left alone. A foot the leg cannot reach stops at
// the reachable point nearest to it at the same height.
#ifndef SMD_CORE_MOTION_FOOT_LOCKING_H_
#define SMD_CORE_MOTION_FOOT_LOCKING_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "core/motion/mesh_motion.h"

namespace smd {

struct FootLockOptions {
  // Sole vertices at most this high (metres above y = 0) in both frames are touching.
  // 0.01: grounded stance feet sit at 0-6 mm (docs/MODEL.md), a lifting foot leaves it;
  // with the earlier root-only locking 0.005 / 0.01 / 0.02 left 12.4 / 11.1 / 12.2 mm of
  // skating on `smd eval shape` (20 sequences), from 21.4 mm.
  double contact_height = 0.01;
  // A foot needs at least this many touching vertices to count as planted.
  int min_touching_vertices = 3;
  // Faster sole motion (m/s) is a swing foot near the floor, never locked. 3.0: the
  // default model's runs glide at about 2 m/s; a swing foot goes 3-5 m/s. On `smd eval
  // shape` (20 sequences) 2 / 3 m/s left 13.2 / 11.8 mm of skating (walks: 13.2 / 5.6),
  // from 21.8 mm; 4 m/s helped only runs, with legs out of reach twice as often.
  double max_planted_speed = 3.0;
  // The correction fades out over this long before and after a stance, so that the
  // swinging foot does not jump. 0.15 s: 3 frames at 20 fps, a third of a walk's swing.
  double blend_seconds = 0.15;
};

// What foot locking needs of the body: each leg's joints (the motion's joint indices)
// and sole vertices, and the skinning weights that carry the bones' motion to the mesh.
struct LegRig {
  struct Leg {
    int hip = -1, knee = -1, ankle = -1;
    std::vector<int> sole;
  };
  std::vector<Leg> legs;
  Eigen::MatrixXf weights;  // [N, J] linear-blend skinning weights, rows summing to 1
};

// The legs of a skeleton: the ankle of each foot (FindFootJoints: SMPL's names), the knee
// as the ankle's parent and the hip as the knee's. `feet`: the sole vertices of
// the left and the right foot (BundleBody::left_foot, right_foot). INVALID_ARGUMENT
// naming what is wrong when a joint is missing, a parent chain is broken, `weights` is
// not [N, J] for J = parents.size() or a sole vertex is outside [0, N).
absl::StatusOr<LegRig> MakeLegRig(const std::vector<int>& parents,
                                  const std::vector<std::string>& joint_names,
                                  Eigen::MatrixXf weights,
                                  const std::vector<std::vector<int>>& feet);

struct FootLockReport {
  int planted_steps = 0;      // (frame pair, foot) samples found planted
  float mean_correction = 0;  // mean horizontal foot correction over the frames it moved, m
  float max_correction = 0;   // the largest, metres
  int unreached_frames = 0;   // (frame, foot) samples where the leg could not reach the foot
};

// Moves vertices and joints (motion->joints must hold the regressed [F, J * 3] joints of
// the rig's skeleton); root rotation and translation stay. INVALID_ARGUMENT for an empty
// motion, fps <= 0, or a rig that does not fit the motion; motion is unchanged on failure.
// Deterministic.
absl::StatusOr<FootLockReport> LockPlantedFeet(const FootLockOptions& options, const LegRig& rig,
                                               MeshMotion* motion);

}  // namespace smd

#endif  // SMD_CORE_MOTION_FOOT_LOCKING_H_
