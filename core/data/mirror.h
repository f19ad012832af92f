// Mirror augmentation: the true left/right reflection x -> -x of a motion, not an axis
// sign flip. A reflected mesh keeps its vertex order only through the body's left/right
// vertex permutation: mirrored vertex v is the reflection of vertex vertex_mirror[v].
// Poses mirror through the joint permutation with axis-angle (ax, ay, az) -> (ax, -ay, -az)
// (S R S with S = diag(-1, 1, 1) is the rotation of that vector), root translation
// x -> -x, and captions swap their left/right words.
//
//   SMD_ASSIGN_OR_RETURN(FrameBatch m, MirrorFrames(frames, body.vertex_mirror));
//   SMD_ASSIGN_OR_RETURN(MotionClip mc, MirrorMotionClip(clip, body.joint_mirror));
//   MirrorCaption("a person waves the left hand")  // "a person waves the right hand"
//
// Every function here is an involution: mirroring twice gives back the input exactly
// (negation and an involutive permutation lose no bits).
#ifndef SMD_CORE_DATA_MIRROR_H_
#define SMD_CORE_DATA_MIRROR_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/data/canonical_motion.h"
#include "core/motion/motion_clip.h"
#include "core/spectral/transform.h"

namespace smd {

// The suffix of a mirrored subject's or clip's id ("s012" -> "s012~m").
inline constexpr char kMirrorSuffix[] = "~m";

// frames: [F, N * 3] (world or canonical meshes) -> out(f, v) = reflect(frames(f, mirror[v])).
// INVALID_ARGUMENT if mirror is not a permutation of size N.
absl::StatusOr<FrameBatch> MirrorFrames(const FrameBatch& frames, const std::vector<int>& mirror);

// rotations: [F, 3 J] axis-angle in SMPL layout -> joint j takes joint mirror[j]'s
// rotation with (ax, -ay, -az). INVALID_ARGUMENT if mirror is not a permutation of size J.
absl::StatusOr<RowMatrixXf> MirrorJointRotations(const RowMatrixXf& rotations,
                                                 const std::vector<int>& joint_mirror);

// [F, 3] root rows: translation (x, y, z) -> (-x, y, z); rotation (x, y, z) -> (x, -y, -z).
RowMatrixXf MirrorTranslations(const RowMatrixXf& translations);
RowMatrixXf MirrorAxisAngles(const RowMatrixXf& axis_angles);

// A posed clip's meshes and root, mirrored. INVALID_ARGUMENT as MirrorFrames.
absl::StatusOr<PosedClip> MirrorPosedClip(const PosedClip& posed,
                                          const std::vector<int>& vertex_mirror);

// The clip of the mirrored motion: rotations and translation as above (the translation
// places joint 0, so for a body whose rest pelvis is off the x = 0 plane pass its rest
// position as `root_rest`: t' = reflect(t + root_rest) - root_rest), captions mirrored,
// id and subject suffixed with kMirrorSuffix (or the suffix removed when present, so
// twice is the identity). The shape is kept: smd's bodies have symmetric shape spaces.
absl::StatusOr<MotionClip> MirrorMotionClip(
    const MotionClip& clip, const std::vector<int>& joint_mirror,
    const Eigen::Vector3f& root_rest = Eigen::Vector3f::Zero());

// Swaps whole words left <-> right (also leftward(s)/rightward(s) and
// clockwise/counterclockwise), keeping the case of the first letter; an involution.
std::string MirrorCaption(absl::string_view caption);

// "s012" -> "s012~m", "s012~m" -> "s012".
std::string MirrorId(absl::string_view id);

// The id without a mirror suffix: the subject whose split a mirrored subject shares.
std::string UnmirroredId(absl::string_view id);

}  // namespace smd

#endif  // SMD_CORE_DATA_MIRROR_H_
