// The motion sample layout of paper §3.1: per frame the root (pelvis) position and
// rotation are separated from the posed mesh, the mesh is made root-centred and
// root-facing (V_c = R^T (V - p)), and transformed to k spectral coefficients. The sample
// x0 is [F, (k + 2), 3]: k coefficient rows, then the root rotation (axis-angle), then the
// root translation with its ground-plane components re-centred on the first frame.
//
//   SMD_ASSIGN_OR_RETURN(PosedClip posed, PoseClip(body_tensors, clip));
//   SMD_ASSIGN_OR_RETURN(CanonicalFrames canon, CanonicaliseFrames(posed));
//   SMD_ASSIGN_OR_RETURN(MotionSample x0, EncodeMotionSample(basis, canon, 0, F));
//   SMD_ASSIGN_OR_RETURN(FrameBatch world, RestoreWorldMesh(basis, x0.rows, x0.ground_origin));
//
// Units: metres, +Y up (the ground plane is x-z), radians. Frame batches are row-major
// [F, R * 3] (frame, row, axis), the layout of core/spectral/transform.h.
#ifndef SMD_CORE_DATA_CANONICAL_MOTION_H_
#define SMD_CORE_DATA_CANONICAL_MOTION_H_

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "core/body/body_forward.h"
#include "core/motion/motion_clip.h"
#include "core/spectral/spectral_basis.h"
#include "core/spectral/transform.h"

namespace smd {

// The posed meshes of a clip in world space.
struct PosedClip {
  FrameBatch vertices;        // [F, N * 3] metres, world
  RowMatrixXf root_position;  // [F, 3] joint 0 (pelvis) posed, world metres
  RowMatrixXf root_rotation;  // [F, 3] joint 0's global rotation, axis-angle radians
  int num_frames() const { return static_cast<int>(vertices.rows()); }
};

// The meshes with the root removed, and the root itself.
struct CanonicalFrames {
  FrameBatch vertices;        // [F, N * 3] V_c = R^T (V - p): pelvis at the origin
  RowMatrixXf root_position;  // [F, 3] p, world metres (not re-centred)
  RowMatrixXf root_rotation;  // [F, 3] R as axis-angle
  int num_frames() const { return static_cast<int>(vertices.rows()); }
};

// One x0 sample and what is needed to put it back where it was.
struct MotionSample {
  // [F, (k + 2) * 3]: per frame k coefficient rows, the root rotation row, the root
  // translation row (x, z re-centred so frame 0 is at x = z = 0; y is the pelvis height).
  FrameBatch rows;
  // (x, 0, z) metres subtracted from the translation row: frame 0's ground position.
  Eigen::Vector3f ground_origin = Eigen::Vector3f::Zero();
  int num_frames() const { return static_cast<int>(rows.rows()); }
  int k() const { return static_cast<int>(rows.cols() / 3) - 2; }
};

// Poses every frame of `clip` in one batched forward pass (core/body/body_forward.h) on
// `body`'s device, under NoGradGuard. INVALID_ARGUMENT if the clip fails
// ValidateMotionClip for the body's joint count, its shape has more components than the
// body, or `body` is not float32.
absl::StatusOr<PosedClip> PoseClip(const BodyModelTensors& body, const MotionClip& clip);

// Separates the root: V_c = R^T (V - p) per frame, R = Rodrigues(root_rotation).
// INVALID_ARGUMENT if the arrays disagree in frame count or are not [F, 3] / [F, N * 3].
absl::StatusOr<CanonicalFrames> CanonicaliseFrames(const PosedClip& posed);

// Inverse of CanonicaliseFrames: V = R V_c + p. Same size checks.
absl::StatusOr<FrameBatch> RestoreFrames(const FrameBatch& canonical_vertices,
                                         const RowMatrixXf& root_position,
                                         const RowMatrixXf& root_rotation);

// x0 for frames [first, first + count) of `frames`: C = U^T V_c at basis.k(), the root
// rotation row, and the root translation row re-centred on frame `first`.
// INVALID_ARGUMENT if the range is out of bounds or the basis has another vertex count.
absl::StatusOr<MotionSample> EncodeMotionSample(const SpectralBasis& basis,
                                                const CanonicalFrames& frames, int first,
                                                int count);

// The world-space meshes of a sample: V = R (U C) + p + ground_origin. Coefficient rows
// beyond basis.k() are refused; fewer are allowed (a lower level of detail).
// rows: [F, (k' + 2) * 3] with k' <= basis.k(). INVALID_ARGUMENT otherwise.
absl::StatusOr<FrameBatch> RestoreWorldMesh(const SpectralBasis& basis, const FrameBatch& rows,
                                            const Eigen::Vector3f& ground_origin =
                                                Eigen::Vector3f::Zero());

// The 3x3 rotation of an axis-angle vector (radians), accurate near zero.
Eigen::Matrix3f AxisAngleMatrix(const Eigen::Vector3f& axis_angle);

}  // namespace smd

#endif  // SMD_CORE_DATA_CANONICAL_MOTION_H_
