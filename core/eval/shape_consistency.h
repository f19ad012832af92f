// Shape consistency of generated motions (paper §4.2): every generated frame's mesh is
// mapped to its T-pose by the shape autoencoder; the identity should not drift within a
// sequence and should match the target body.
//
//   ShapeConsistencyMeter meter(&bundle.shape, bundle.basis);
//   meter.Add(x0_coefficients, target_coefficients);     // once per generated sequence
//   ShapeConsistency r = meter.Result();                 // mm, mean +- std over vertices
//
// Per sequence, with T(C) = U * decode(encode(C)) the T-pose the shape autoencoder sees in
// the canonical mesh with coefficients C:
//   within:      |T(C_f) - mean_f T(C_f)| over frames f and vertices
//   target:      |T(C_f) - T(C_target)|: the target passes through the same autoencoder, so
//                a target in any pose works, as in the paper
//   compression: |V_target - U U^T V_target|, the basis's own error on the target mesh,
//                the floor the other two are read against
#ifndef SMD_CORE_EVAL_SHAPE_CONSISTENCY_H_
#define SMD_CORE_EVAL_SHAPE_CONSISTENCY_H_

#include <cstdint>

#include <torch/torch.h>

#include "core/model/model_bundle.h"

namespace smd {

struct MeanStd {
  double mean = 0, std = 0;
};

struct ShapeConsistency {
  MeanStd within_mm, target_mm, compression_mm;
  int64_t sequences = 0;
};

class ShapeConsistencyMeter {
 public:
  // `shape` must outlive the meter; basis [N, k] on the shape model's device.
  ShapeConsistencyMeter(ShapeModel* shape, torch::Tensor basis);

  // coefficients: [F, k, 3] canonical coefficients of a generated sequence (x0's first k
  // rows, un-normalised); target_vertices: [N, 3] the target mesh, pelvis-centred.
  void Add(const torch::Tensor& coefficients, const torch::Tensor& target_vertices);
  ShapeConsistency Result() const;

 private:
  struct Sums {
    double sum = 0, sum_sq = 0;
    int64_t count = 0;
    void Add(const torch::Tensor& distances);  // metres
    MeanStd MillimetreStats() const;
  };
  torch::Tensor TPose(const torch::Tensor& coefficients);  // [B, k, 3] -> [B, N, 3]

  ShapeModel* shape_;
  torch::Tensor basis_;
  Sums within_, target_, compression_;
  int64_t sequences_ = 0;
};

}  // namespace smd

#endif  // SMD_CORE_EVAL_SHAPE_CONSISTENCY_H_
