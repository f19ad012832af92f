// "a person walks forward" from the bundled default model for a body it never saw,
// finished as smd generate finishes it (FinishedMeshMotion): a real generated motion for
// tests of what users do with one (exports, the viewer).
//
//   absl::StatusOr<MeshMotion> m = testing::BundledWalk(testing::WalkSpec{});
#ifndef SMD_TESTS_TESTING_BUNDLED_WALK_H_
#define SMD_TESTS_TESTING_BUNDLED_WALK_H_

#include <string>

#include <torch/torch.h>

#include "core/body/body_forward.h"
#include "core/body/poses.h"
#include "core/body/procedural_body.h"
#include "core/model/model_bundle.h"
#include "core/model/motion_generator.h"
#include "core/util/status_macros.h"

namespace smd::testing {

struct WalkSpec {
  int frames = 40;
  uint64_t seed = 5;
  int steps = 10;            // DDIM
  uint32_t shape_seed = 77;  // RandomShape of the procedural body, in the T-pose
};

inline absl::StatusOr<MeshMotion> BundledWalk(const WalkSpec& spec) {
  SMD_ASSIGN_OR_RETURN(ModelBundle bundle,
                       LoadModelBundle(std::string(SMD_SOURCE_DIR) + "/models/smd-default.smdmodel", torch::kCPU));
  SMD_ASSIGN_OR_RETURN(BodyModel body, BuildProceduralBody());
  SMD_ASSIGN_OR_RETURN(BodyModelTensors tensors, BodyModelTensors::Create(body, c10::Device(c10::kCPU)));
  SMD_ASSIGN_OR_RETURN(Vertices target,
                       PoseVertices(tensors, RandomShape(body, spec.shape_seed), TPose(body.num_joints())));
  MotionGenerator gen(&bundle);
  GenerateOptions options;
  options.frames = spec.frames;
  options.seed = spec.seed;
  options.sampler.steps = spec.steps;
  SMD_ASSIGN_OR_RETURN(torch::Tensor z_d, gen.TextEmbedding("a person walks forward"));
  SMD_ASSIGN_OR_RETURN(torch::Tensor z_s, gen.ShapeEmbedding(target));
  SMD_ASSIGN_OR_RETURN(torch::Tensor x0, gen.Generate(z_d, z_s, options));
  return FinishedMeshMotion(bundle, x0);
}

}  // namespace smd::testing

#endif  // SMD_TESTS_TESTING_BUNDLED_WALK_H_
