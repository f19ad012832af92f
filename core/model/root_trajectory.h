// The denoiser's representation of the root translation: per-frame ground velocity in the
// body's heading frame, and the absolute pelvis height.
//
// The dataset's x0 (core/data/canonical_motion.h) stores the root translation as a
// position re-centred on the first frame. The first default model, trained on positions,
// barely travelled (a walk covered 0.3 m in 4 s): positions over a window spread from 0
// to ~20 m, so after normalisation a walk's trajectory is a small, heading-dependent
// signal the model averaged away. Velocities in the heading frame are the same for every
// walk at a given speed whichever way it faces, as in HumanML3D's root features.
//
//   model rows (translation row t) = ( R_y(-θ_t) (p_t - p_{t-1}) ).xz, with p_t.y kept
//
// θ_t is the heading (yaw) of frame t's root rotation row: the angle of the body's
// forward (+Z) axis in the ground plane. p_{-1} is the origin, so with re-centred samples
// frame 0's velocity is zero and integration (a prefix sum) restores the positions exactly.
// Padded frames follow the valid ones, so they never change a valid frame's position.
// Every function is differentiable (the losses use FromRootVelocity on predictions) and
// runs on the tensors' device.
#ifndef SMD_CORE_MODEL_ROOT_TRAJECTORY_H_
#define SMD_CORE_MODEL_ROOT_TRAJECTORY_H_

#include <torch/torch.h>

namespace smd {

// rows: [..., F, k + 2, 3] with the root rotation at row k and the root translation at row
// k + 1 (positions). Returns the same rows with the translation row in the velocity form.
torch::Tensor ToRootVelocity(const torch::Tensor& rows);

// Inverse of ToRootVelocity: integrates the velocity row back to positions.
torch::Tensor FromRootVelocity(const torch::Tensor& rows);

// The same integration along given headings `theta` [..., F] instead of the rows' own.
// The losses integrate a prediction along the data's headings: along its own, a heading
// the model cannot yet know (a turn, at high noise) shrinks the best guess of every world
// position towards the start, so the cheapest prediction is a root that hardly moves
// (walks at half the data's pace, the bundle of 15 Dec 2026). Along the data's headings
// the positions are linear in the predicted velocities, whose best guess is then the
// data's own; the heading is still learnt, from the rotation rows.
torch::Tensor FromRootVelocityAlong(const torch::Tensor& rows, const torch::Tensor& theta);

// The heading θ [...] of axis-angle rotations [..., 3]: atan2 of the rotated +Z axis's x and z.
torch::Tensor HeadingAngle(const torch::Tensor& axis_angle);

// One window turned about +Y so that its first frame faces +Z (heading 0), as HumanML3D
// canonicalises its motions: the root rotation rows become R_y(-θ_0) R_t and the
// translation rows R_y(-θ_0) p_t. The coefficient rows (the root-removed mesh) and the
// velocity form do not change.
//
// Why the trainer applies it to every crop: the dataset's motions start facing anywhere,
// so at high noise the heading is unknowable, and the losses on world positions (L_pos,
// L_res, L_foot integrate the velocity along the predicted heading) are then smallest
// for a root that does not move. A model trained so predicts walks that barely travel
// (0.17 m/s against the data's 1.5 m/s, the bundled model of 13 Dec 2026) whose stance
// feet slide. With the first frame's heading fixed, only turns are uncertain.
//
// rows: [F, k + 2, 3] float32 on the CPU, positions form, frame 0 at x = z = 0 (the
// turn is about the origin). Returns a new tensor.
torch::Tensor FaceForward(const torch::Tensor& rows);

}  // namespace smd

#endif  // SMD_CORE_MODEL_ROOT_TRAJECTORY_H_
