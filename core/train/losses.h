// The training losses of paper §3.5 (Eq. 16-20) for a batch of x0 predictions.
//
// Reductions are means (over valid frames, and over the elements of each term) rather
// than the paper's sums, following the convention of the motion-diffusion code the
// paper's Table 1 weights were tuned with; padded frames never contribute.
//
// The rows are in the denoiser's representation (core/model/root_trajectory.h: the root
// translation row holds heading-frame velocities); L_pos and L_res integrate it back and
// compare world positions, as the paper defines them.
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
//   L       (Eq. 20)  lambda_d L_diff + lambda_c L_coef + lambda_m L_mesh + lambda_p L_pos
//                     + lambda_r L_res
#ifndef SMD_CORE_TRAIN_LOSSES_H_
#define SMD_CORE_TRAIN_LOSSES_H_

#include <torch/torch.h>

#include "core/model/normalizer.h"
#include "core/model/root_trajectory.h"

namespace smd {

struct LossWeights {  // Table 1
  float diffusion = 1, coefficient = 1, mesh = 1, position = 50, residual = 1e4;
  // Weight of each of the two root rows in L_diff relative to one coefficient row. Not in
  // the paper: with k = 256 coefficient rows the trajectory would be under 1 % of L_diff.
  float root_rows = 1;
};

struct LossTerms {
  torch::Tensor diffusion, coefficient, mesh, position, residual, total;  // scalars
};

// pred_n, target_n: [B, F, k + 2, 3] normalised model rows; mask [B, F] bool; coefficient_weights
// [k, 3] (CoefficientWeights); num_vertices: N of the body the basis belongs to.
LossTerms ComputeLosses(const torch::Tensor& pred_n, const torch::Tensor& target_n,
                        const torch::Tensor& mask, const Normalizer& normalizer,
                        const torch::Tensor& coefficient_weights, int num_vertices,
                        const LossWeights& weights);

// w = std^2 / mean(std^2) over the coefficient rows of `normalizer`: [k, 3].
torch::Tensor CoefficientWeights(const Normalizer& normalizer);

// L_mesh from coefficients (un-normalised, [B, F, k, 3]) by Parseval; see above.
torch::Tensor CanonicalMeshLoss(const torch::Tensor& pred, const torch::Tensor& target,
                                const torch::Tensor& mask, int num_vertices);

}  // namespace smd

#endif  // SMD_CORE_TRAIN_LOSSES_H_
