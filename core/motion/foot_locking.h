// Holding planted feet still: removes the horizontal sliding of feet that are on the
// ground ("foot skating") from a world-space mesh motion by moving the whole body
// against it, so the body travels by what its stance legs push rather than by feet
// gliding over the floor.
//
//   SMD_RETURN_IF_ERROR(GroundMeshMotion({}, &motion).status());  // heights first
//   SMD_ASSIGN_OR_RETURN(FootLockReport r, LockPlantedFeet({}, feet, &motion));
//
// Between two frames, a foot is planted when enough of its sole vertices are within
// contact_height of the ground in both frames and their mean horizontal displacement is
// below max_planted_speed (faster is a swing foot brushing the floor). The body is then
// translated horizontally by minus that displacement (the mean over planted feet, weighted
// by their touching vertices), and the offset carries on to later frames; frames with no
// planted foot keep the motion's own horizontal velocity. It is a root-only correction:
// it cannot stop a planted foot that rotates or two planted feet that slide apart (that
// needs leg IK), and it does not change heights, so apply it after grounding.
#ifndef SMD_CORE_MOTION_FOOT_LOCKING_H_
#define SMD_CORE_MOTION_FOOT_LOCKING_H_

#include <vector>

#include "absl/status/statusor.h"
#include "core/motion/mesh_motion.h"

namespace smd {

struct FootLockOptions {
  // Sole vertices at most this high (metres above y = 0) in both frames are touching.
  // 0.01: grounded stance feet sit at 0-6 mm (docs/MODEL.md), a lifting foot leaves it;
  // on `smd eval shape` (20 sequences) 0.005 / 0.01 / 0.02 left 12.4 / 11.1 / 12.2 mm of
  // skating, from 21.4 mm.
  double contact_height = 0.01;
  // A foot needs at least this many touching vertices to count as planted.
  int min_touching_vertices = 3;
  // Faster sole motion (m/s) is a swing foot near the floor, never locked. 2.0: above the
  // skating of the default model's runs (~1.6 m/s), below a swing foot's 3-5 m/s.
  double max_planted_speed = 2.0;
};

struct FootLockReport {
  int planted_steps = 0;       // frame pairs with at least one planted foot
  float mean_correction = 0;   // mean horizontal correction over those, metres per frame
  float total_offset = 0;      // horizontal distance between the first and last frame's offset
};

// `feet`: sole vertex indices of each foot (BundleBody::left_foot, right_foot). Shifts
// vertices, joints and root translation in x and z. INVALID_ARGUMENT for an empty motion,
// fps <= 0 or a foot vertex out of range; motion is unchanged on failure. Deterministic.
absl::StatusOr<FootLockReport> LockPlantedFeet(const FootLockOptions& options,
                                               const std::vector<std::vector<int>>& feet,
                                               MeshMotion* motion);

}  // namespace smd

#endif  // SMD_CORE_MOTION_FOOT_LOCKING_H_
