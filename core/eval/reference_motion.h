// Real motion to read generated motion against: the procedural motion library's own clip
// of an action on a given body, in the form the denoiser generates (canonical spectral
// coefficients, core/data/canonical_motion.h). Through the shape autoencoder it gives the
// shape consistency a perfect generator would score, the floor the encoder sets (as the
// basis compression is the floor the basis sets).
//
//   SMD_ASSIGN_OR_RETURN(ReferenceMotion real,
//                        ProceduralReferenceMotion(body, tensors, basis, "walk", shape, 60, 7));
//   meter.Add(real.coefficients, target_vertices);            // core/eval/shape_consistency.h
//   double v = GroundSpeed(real.root_translation, real.fps);   // core/eval/ground_speed.h
#ifndef SMD_CORE_EVAL_REFERENCE_MOTION_H_
#define SMD_CORE_EVAL_REFERENCE_MOTION_H_

#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <torch/torch.h>

#include "absl/status/statusor.h"
#include "core/body/body_forward.h"
#include "core/body/body_model.h"

namespace smd {

struct ReferenceMotion {
  torch::Tensor coefficients;  // [frames, k, 3] float32 on the CPU
  // [frames, 3] metres, +Y up: the clip's root translation (joint 0's offset from its rest
  // position), whose horizontal path is the pelvis'.
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> root_translation;
  double fps = 20;
};

// coefficients [frames, k, 3] float32 on the CPU: C = U^T V_c per frame of the clip
// SampleProceduralSpec(action, shape, seed) with `frames` frames at 20 fps, V_c the posed
// mesh with its root removed. `basis` [N, k] on any device; `tensors` built from `body`.
// INVALID_ARGUMENT for an unknown action, a body without SMPL's 24 joints, a shape longer
// than the body's, or a basis of another vertex count.
absl::StatusOr<ReferenceMotion> ProceduralReferenceMotion(const BodyModel& body,
                                                          const BodyModelTensors& tensors,
                                                          const torch::Tensor& basis,
                                                          const std::string& action,
                                                          const Eigen::VectorXf& shape,
                                                          int frames, uint32_t seed);

}  // namespace smd

#endif  // SMD_CORE_EVAL_REFERENCE_MOTION_H_
