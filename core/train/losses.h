// The training losses of paper §3.5 (Eq. 16-20) for a batch of x0 predictions.
//
// Reductions are means (over valid frames, and over the elements of each term) rather
// than the paper's sums, following the convention of the motion-diffusion code the
// paper's Table 1 weights were tuned with; padded frames never contribute.
//
// The rows are in the denoiser's representation (core/model/root_trajectory.h: the root
// translation row holds heading-frame velocities); L_pos and L_res integrate it back and
// compare world positions, as the paper defines them. They integrate the predicted
// velocities along the data's headings (FromRootVelocityAlong says why), so a heading
// error costs in the rotation rows only, never in a shorter path.
//
//   L_diff  (Eq. 8)   mean (x0_n - x0hat_n)^2 over all rows, normalised units, each root
//                     row weighted `root_rows` times a coefficient row (1 in the paper)
//   L_coef  (Eq. 16)  mean w * (C_n - Chat_n)^2 over the coefficient rows, with w the
//                     training-set variance of each (coefficient, axis) divided by its
//                     mean: low frequencies, which carry most of the shape, weigh more
//   L_mesh  (Eq. 17)  mean over vertices of |M - Mhat|^2 for the canonical meshes, in m^2.
//                     The basis is orthonormal, so sum_v |U (C - Chat)|^2 = |C - Chat|^2
//                     (Parseval): computed from the coefficients without decoding
//   L_pos   (Eq. 18)  mean (R - Rhat)^2 + (P - Phat)^2, radians and metres
//   L_res   (Eq. 19)  mean ((P_i - P_i-1) - (Phat_i - Phat_i-1))^2 over valid frame pairs
//   L_foot  (not in the paper) mean over valid frame pairs and sole vertices of
//                     |(W_i - W_i-1) - (What_i - What_i-1)|^2 with W = R (U_feet C) + P the
//                     world position of the feet's sole vertices: the feet move as the
//                     data's do, so a planted foot stays planted. L_res does this for the
//                     root only; without it a foot can slide while the root is right
//   L_ground (not in the paper) mean over valid frames of (min_v What_v.y - min_v W_v.y)^2
//                     over the sole vertices: the lowest sole is as high as the data's,
//                     which is on the ground whenever a foot is down. L_foot is blind to
//                     a constant height error, and the bundle of 15 Dec 2026 sank its feet
//                     20 mm into the ground (0 in the data)
//   L       (Eq. 20)  lambda_d L_diff + lambda_c L_coef + lambda_m L_mesh + lambda_p L_pos
//                     + lambda_r L_res + lambda_f L_foot + lambda_g L_ground
#ifndef SMD_CORE_TRAIN_LOSSES_H_
#define SMD_CORE_TRAIN_LOSSES_H_

#include <vector>

#include <torch/torch.h>

#include "core/model/normalizer.h"
#include "core/model/root_trajectory.h"

namespace smd {

struct LossWeights {  // Table 1
  float diffusion = 1, coefficient = 1, mesh = 1, position = 50, residual = 1e4;
  // Weight of each of the two root rows in L_diff relative to one coefficient row. Not in
  // the paper: with k = 256 coefficient rows the trajectory would be under 1 % of L_diff.
  float root_rows = 1;
  float foot = 0;    // L_foot; 0 in Table 1
  float ground = 0;  // L_ground; 0 in Table 1
};

struct LossTerms {
  torch::Tensor diffusion, coefficient, mesh, position, residual, foot, ground, total;  // scalars
};

// pred_n, target_n: [B, F, k + 2, 3] normalised model rows; mask [B, F] bool; coefficient_weights
// [k, 3] (CoefficientWeights); num_vertices: N of the body the basis belongs to;
// foot_basis: [n, k] the basis rows of the sole vertices (FootBasis), or undefined, which
// makes L_foot and L_ground 0.
LossTerms ComputeLosses(const torch::Tensor& pred_n, const torch::Tensor& target_n,
                        const torch::Tensor& mask, const Normalizer& normalizer,
                        const torch::Tensor& coefficient_weights, int num_vertices,
                        const LossWeights& weights, const torch::Tensor& foot_basis = {});

// The rows [n, k] of `basis` [N, k] at the sole vertices `feet` (indices into N).
torch::Tensor FootBasis(const torch::Tensor& basis, const std::vector<int>& feet);

// w = std^2 / mean(std^2) over the coefficient rows of `normalizer`: [k, 3].
torch::Tensor CoefficientWeights(const Normalizer& normalizer);

// L_mesh from coefficients (un-normalised, [B, F, k, 3]) by Parseval; see above.
torch::Tensor CanonicalMeshLoss(const torch::Tensor& pred, const torch::Tensor& target,
                                const torch::Tensor& mask, int num_vertices);

}  // namespace smd

#endif  // SMD_CORE_TRAIN_LOSSES_H_
