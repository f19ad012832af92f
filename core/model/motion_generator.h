// Generation with a trained bundle: a target body mesh and a text or action in, a motion
// out (paper Algorithm 1 with the guidance of Eq. 15 and the samplers of
// core/diffusion/sampler.h).
//
//   MotionGenerator gen(&bundle);
//   SMD_ASSIGN_OR_RETURN(torch::Tensor z_s, gen.ShapeEmbedding(mesh.vertices));
//   SMD_ASSIGN_OR_RETURN(torch::Tensor z_d, gen.TextEmbedding("a person walks forward"));
//   SMD_ASSIGN_OR_RETURN(torch::Tensor x0, gen.Generate(z_d, z_s, options));  // [F, k + 2, 3]
//   torch::Tensor verts = WorldVertices(bundle, x0);                         // [F, N, 3]
//
// The target mesh may be in any pose: the shape encoder was trained to see through pose.
// It is centred on its regressed pelvis, as the training meshes were; its facing is taken
// as is (a user's mesh carries no root rotation to remove), which suits T-pose and
// A-pose bodies facing +Z, the body model's convention.
//
// Same bundle, inputs and seed give the same motion: the noise comes from a CPU generator
// seeded per call (also when the model runs on CUDA), never from global state.
#ifndef SMD_CORE_MODEL_MOTION_GENERATOR_H_
#define SMD_CORE_MODEL_MOTION_GENERATOR_H_

#include <cstdint>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "absl/status/statusor.h"
#include "core/diffusion/guidance.h"
#include "core/diffusion/noise_schedule.h"
#include "core/diffusion/sampler.h"
#include "core/geometry/mesh.h"
#include "core/model/model_bundle.h"
#include "core/motion/mesh_motion.h"

namespace smd {

// Callers start from DefaultGenerateOptions(bundle), so that sampler and guidance default
// to the bundle's own (ModelBundle::defaults).
struct GenerateOptions {
  int frames = 60;
  uint64_t seed = 0;
  SamplerSpec sampler;
  GuidanceScales guidance;
};
GenerateOptions DefaultGenerateOptions(const ModelBundle& bundle);

// One motion's share of a batched denoising step: the server advances many requests, each
// at its own timestep of its own sampler with its own conditions and guidance, in one
// forward (GuidedPredictions).
struct DenoiseItem {
  torch::Tensor x_t;      // [F, k + 2, 3] normalised
  int timestep = 1;
  torch::Tensor dynamic;  // [latent]
  torch::Tensor shape;    // [shape_dim]
  GuidanceScales guidance;
};

// The guided x0 prediction [F_i, k + 2, 3] of every item, from one STAE forward over all
// their guidance rows (Eq. 15; rows of weight 0 skipped), padded to the longest item and
// masked, so each result equals the item's prediction alone up to float rounding.
// REQUIRES: items not empty, valid guidance. Whatever LibTorch throws (a tensor of the
// wrong shape or device, out of memory) comes back as a Status, never as an exception.
absl::StatusOr<std::vector<torch::Tensor>> GuidedPredictions(ModelBundle& bundle,
                                                             const std::vector<DenoiseItem>& items);

class MotionGenerator {
 public:
  // `bundle` must outlive the generator. REQUIRES: bundle loaded (LoadModelBundle).
  explicit MotionGenerator(ModelBundle* bundle);

  // z_s [shape_dim] of a mesh in the bundle's topology (vertex count checked; the caller
  // checks faces with CheckBundleTopology). INVALID_ARGUMENT naming "mesh" for a wrong
  // vertex count or non-finite coordinates.
  absl::StatusOr<torch::Tensor> ShapeEmbedding(const Vertices& vertices);
  // z_d [latent]. INVALID_ARGUMENT for an empty text or an unknown action. A text's words
  // that the model does not know are mapped onto ones it does (bundle.prompt_mapper).
  absl::StatusOr<torch::Tensor> TextEmbedding(const std::string& text);
  absl::StatusOr<torch::Tensor> ActionEmbedding(const std::string& action);

  // The same embeddings for many inputs in one encoder call each (the server batches the
  // requests that arrive together): [B, shape_dim] and [B, latent], row b for input b,
  // equal to the single-input call up to float rounding. The first bad input fails the
  // call, its message prefixed with "[b] ". REQUIRES: inputs not empty.
  absl::StatusOr<torch::Tensor> ShapeEmbeddings(const std::vector<Vertices>& meshes);
  absl::StatusOr<torch::Tensor> TextEmbeddings(const std::vector<std::string>& texts);
  absl::StatusOr<torch::Tensor> ActionEmbeddings(const std::vector<std::string>& actions);

  // x0 [F, k + 2, 3], un-normalised, on the bundle's device. INVALID_ARGUMENT for frames
  // outside [1, max_frames], bad sampler steps or guidance.
  absl::StatusOr<torch::Tensor> Generate(const torch::Tensor& dynamic, const torch::Tensor& shape,
                                         const GenerateOptions& options);
  // Many motions of options.frames frames at once, each sampler step one batched forward
  // (GuidedPredictions): dynamic [B, latent], shape [B, shape_dim], seeds [B] (options.seed
  // is not read). Element b is x0 [F, k + 2, 3] of Generate(dynamic[b], shape[b], options
  // with seed seeds[b]), up to float rounding: each motion draws its noise from its own
  // generator. Generate's errors, and INVALID_ARGUMENT if the batch sizes differ or are 0.
  absl::StatusOr<std::vector<torch::Tensor>> GenerateBatch(const torch::Tensor& dynamic, const torch::Tensor& shape,
                                                           const GenerateOptions& options,
                                                           const std::vector<uint64_t>& seeds);

  const NoiseSchedule& schedule() const { return schedule_; }

 private:
  ModelBundle* bundle_;
  NoiseSchedule schedule_;
};

// The motion rows [..., F, k + 2, 3] (un-normalised, root translation as positions) of the
// denoiser's normalised rows x_n: denormalised, root velocity integrated. INTERNAL or
// INVALID_ARGUMENT for what LibTorch throws (x_n of the wrong shape or device).
absl::StatusOr<torch::Tensor> DecodeSample(const ModelBundle& bundle, const torch::Tensor& x_n);

// World-space vertices [F, N, 3] of x0 [F, k + 2, 3]: V = R(root rotation) (U C) + root
// translation, using the first `k_prime` coefficients (all if <= 0).
torch::Tensor WorldVertices(const ModelBundle& bundle, const torch::Tensor& x0, int k_prime = 0);
// Joints [F, J, 3] regressed from world vertices [F, N, 3].
torch::Tensor RegressJoints(const ModelBundle& bundle, const torch::Tensor& vertices);
// The body's joints in its rest (T) pose [J, 3]: regressed from the template vertices.
// Skeletal exports (BVH) use it as their rest pose; GetBody sends it to clients.
torch::Tensor RestJoints(const ModelBundle& bundle);
// The world-space meshes, joints and root trajectory of x0, on the CPU, for export.
MeshMotion ToMeshMotion(const ModelBundle& bundle, const torch::Tensor& x0, int k_prime = 0);

// The rows [F, k + 2, 3] of a world-space motion of the bundle's body: the root-relative
// coefficients of its vertices (through the orthonormal basis, the least-squares fit),
// its root rotation and its root translation. Of ToMeshMotion(x0), x0 again up to float
// error. On the basis's device.
torch::Tensor MotionRows(const ModelBundle& bundle, const MeshMotion& motion);
// Replaces the motion's vertices by their projection onto the basis (the decode of
// MotionRows) and its joints by those regressed from them: after foot locking has bent
// the legs, so that the coefficients a client decodes give the same meshes.
void ProjectOntoBasis(const ModelBundle& bundle, MeshMotion* motion);

// The motion smd hands to users: ToMeshMotion, then planted feet put on the ground
// (GroundMeshMotion) and held still by bending the legs (LockPlantedFeet; skipped, with a
// warning, for a bundle without skinning weights), then ProjectOntoBasis. smd generate, smd eval and smd-server all
// use it, so they return the same motion for the same x0. What LibTorch throws on the way
// comes back as a Status.
absl::StatusOr<MeshMotion> FinishedMeshMotion(const ModelBundle& bundle, const torch::Tensor& x0,
                                              int k_prime = 0);

}  // namespace smd

#endif  // SMD_CORE_MODEL_MOTION_GENERATOR_H_
