// `smd train-shape`: trains the shape autoencoder (paper §3.4, Eq. 12-14) on a dataset's
// subjects and writes `out/shape.smdshape` for `smd train`.
//
// Each step takes `bodies_per_batch` distinct training subjects, each in its T-pose and in
// a random frame of one of its training windows (canonical coefficients,
// core/data/dataset_format.h; a subject without windows uses its stored posed meshes), and
// minimises
//
//   L = mesh_weight * L_mesh + contrast_weight * L_contrast
//   L_mesh      Eq. 13: both decodings against the T-pose, per-vertex squared error (m^2),
//               by Parseval from the coefficients
//   L_contrast  Eq. 14: for body i, -log( exp(sim(z_i^t, z_i^a) / tau) /
//               sum_{k != i} exp(sim(z_i^t, z_k) / tau) ), sim the cosine similarity and
//               z_k every embedding (T-pose and posed) of the other bodies in the batch.
//               As in the paper the positive pair is left out of the denominator.
//
// metrics.jsonl gets the losses and, per validation, the held-out subjects' T-pose
// reconstruction error (mm) and the mean embedding distance between two poses of one body
// against that between different bodies.
#ifndef SMD_CORE_TRAIN_SHAPE_TRAINER_H_
#define SMD_CORE_TRAIN_SHAPE_TRAINER_H_

#include <string>

#include <c10/core/Device.h>

#include "absl/status/statusor.h"
#include "core/train/train_config.h"

namespace smd {

struct ShapeTrainReport {
  int64_t steps = 0;
  double reconstruction_mm = 0;   // held-out subjects, T-pose from a posed mesh, mean
  double same_body_distance = 0;  // held-out: mean embedding distance, same body, two poses
  double other_body_distance = 0; // held-out: mean distance between different bodies
  std::string model;              // path of shape.smdshape
};

inline constexpr char kShapeModelFileName[] = "shape.smdshape";

absl::StatusOr<ShapeTrainReport> TrainShapeModel(const ShapeTrainConfig& config,
                                                 const c10::Device& device,
                                                 bool show_progress = true);

}  // namespace smd

#endif  // SMD_CORE_TRAIN_SHAPE_TRAINER_H_
