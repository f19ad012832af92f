#include "core/eval/reference_motion.h"

#include <vector>

#include "core/data/canonical_motion.h"
#include "core/motion/procedural_motion.h"
#include "core/spectral/tensor_transform.h"
#include "core/util/status_macros.h"

namespace smd {

absl::StatusOr<ReferenceMotion> ProceduralReferenceMotion(const BodyModel& body,
                                                          const BodyModelTensors& tensors,
                                                          const torch::Tensor& basis,
                                                          const std::string& action,
                                                          const Eigen::VectorXf& shape,
                                                          int frames, uint32_t seed) {
  SMD_ASSIGN_OR_RETURN(Action a, ParseAction(action));
  ProceduralClipSpec spec =
      SampleProceduralSpec(a, std::vector<float>(shape.data(), shape.data() + shape.size()), seed);
  spec.num_frames = frames;
  SMD_ASSIGN_OR_RETURN(MotionClip clip, GenerateProceduralClip(body, spec));
  SMD_ASSIGN_OR_RETURN(PosedClip posed, PoseClip(tensors, clip));
  SMD_ASSIGN_OR_RETURN(CanonicalFrames canon, CanonicaliseFrames(posed));
  torch::Tensor v = torch::from_blob(canon.vertices.data(),
                                     {canon.vertices.rows(), canon.vertices.cols() / 3, 3},
                                     torch::kFloat32);
  ReferenceMotion out;
  SMD_ASSIGN_OR_RETURN(out.coefficients,  // a new tensor: `canon` may go
                       SpectralForwardTensor(basis.to(torch::kCPU), v));
  out.root_translation = clip.root_translation;
  out.fps = clip.fps;
  return out;
}

}  // namespace smd
