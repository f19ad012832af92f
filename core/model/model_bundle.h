// The files that carry trained models:
//
//   .smdshape   the shape autoencoder (smd train-shape), with its input normalisation and
//               the body it was trained on;
//   .smdmodel   the serving bundle (smd train): the STAE denoiser and condition encoders
//               with EMA weights, their configs, the normalisation statistics, the text
//               vocabulary and action names, the frozen shape model, and what is needed to
//               turn coefficients into meshes and joints on that body: the spectral basis,
//               the template mesh, the joint regressor and skeleton.
//
// Both are array files (core/util/array_file.h: magic, version, named .npy arrays, CRC;
// weights named "stae/<parameter>", ..., the shape model's under "shape/" in a bundle, JSON
// metadata under "meta"). Loaders check every piece against the others (sizes, vocabulary and action counts, the basis and faces against the
// stored topology hash) and refuse a bundle that does not hold together with a message
// naming the file and the mismatch.
//
//   SMD_ASSIGN_OR_RETURN(ModelBundle bundle, LoadModelBundle("models/smd-default.smdmodel", device));
//   SMD_RETURN_IF_ERROR(CheckBundleTopology(bundle, mesh));   // before using a user's mesh
#ifndef SMD_CORE_MODEL_MODEL_BUNDLE_H_
#define SMD_CORE_MODEL_MODEL_BUNDLE_H_

#include <cstdint>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/body/body_model.h"
#include "core/diffusion/guidance.h"
#include "core/diffusion/sampler.h"
#include "core/geometry/mesh.h"
#include "core/model/dynamic_encoder.h"
#include "core/model/model_config.h"
#include "core/model/shape_autoencoder.h"
#include "core/model/stae.h"
#include "core/model/text_vocabulary.h"
#include "core/model/torchscript_text_encoder.h"
#include "core/spectral/spectral_basis.h"
#include "core/model/normalizer.h"
#include "core/motion/foot_locking.h"
#include "core/text/prompt_mapper.h"

namespace smd {

inline constexpr char kShapeModelMagic[] = "SMDSHAPE";
inline constexpr char kModelBundleMagic[] = "SMDMODEL";
// Shape model version 2, bundle version 3: array files (versions before held LibTorch
// archives). Bundle version 2: the translation row is normalised in velocity form
// (core/model/root_trajectory.h).
inline constexpr uint32_t kShapeModelVersion = 2;
inline constexpr uint32_t kModelBundleVersion = 3;

// The body a model was trained on, as far as generation needs it.
struct BundleBody {
  std::string body_model_id;
  uint64_t body_model_hash = 0;
  uint64_t topology_hash = 0;
  torch::Tensor template_vertices;  // [N, 3] float32, T-pose at zero shape
  torch::Tensor faces;              // [M, 3] int64
  torch::Tensor joint_regressor;    // [J, N] float32 (dense)
  // [N, J] float32 linear-blend skinning weights, for bending the legs of generated
  // motions (foot locking). Undefined in bundles written before they were stored.
  torch::Tensor skinning_weights;
  std::vector<int> parents;         // [J]
  std::vector<std::string> joint_names;
  std::vector<int> left_foot, right_foot;  // sole vertices (core/motion/foot_contact.h)
  // The body model's shape space, so that a body can be named by its shape parameters:
  // [S, N, 3] float32 offsets per unit of each coefficient, and what each one means.
  // Undefined / empty in bundles written before it was stored.
  torch::Tensor shape_directions;
  std::vector<ShapeComponent> shape_components;
  int num_vertices() const { return static_cast<int>(template_vertices.size(0)); }
  int num_shape_components() const { return static_cast<int>(shape_components.size()); }

  static BundleBody FromBodyModel(const BodyModel& body);
  Mesh TemplateMesh() const;
  // The T-pose vertices [N, 3] (CPU) of the body with these shape parameters (missing ones
  // are 0). INVALID_ARGUMENT naming `field` when there are more values than components, a
  // value is not finite or lies outside its component's range, or the bundle has no shape
  // space.
  absl::StatusOr<Vertices> ShapedVertices(const std::vector<float>& parameters,
                                          const std::string& field) const;
  // The legs that foot locking bends (core/motion/foot_locking.h). FAILED_PRECONDITION
  // when the bundle has no skinning weights, INVALID_ARGUMENT when the skeleton has no
  // legs MakeLegRig can find.
  absl::StatusOr<LegRig> Legs() const;
};

struct ShapeModel {
  ShapeAutoencoderConfig config;
  ShapeAutoencoder net{nullptr};
  torch::Tensor mean, std;  // [k, 3] input normalisation (the dataset's coefficient rows)
  std::string body_model_id;
  uint64_t topology_hash = 0;

  // Canonical coefficients [B, k, 3] (un-normalised) -> z_s [B, latent], no gradient.
  torch::Tensor Embed(const torch::Tensor& coefficients);
  // z_s [B, latent] -> the T-pose's canonical coefficients [B, k, 3], un-normalised (the
  // decoder's output scaled back by std and mean). Keeps the gradient, for training.
  torch::Tensor Decode(const torch::Tensor& z);
};

// How a bundle's model samples when the caller does not say: the server, smd-client (through
// GetModelInfo), smd generate and smd eval all read them from the bundle, nowhere else.
// Stored in the bundle's metadata as "generation_defaults"; a bundle written before it
// existed loads with the values below (DDIM-50, the paper's Table 1 scales).
struct GenerationDefaults {
  SamplerSpec sampler{SamplerKind::kDdim, 50};
  GuidanceScales guidance{0.85f, 0.7f};
};

struct ModelBundle {
  StaeConfig config;
  GenerationDefaults defaults;
  int diffusion_steps = 1000;
  // The noise schedule is NoiseSchedule::Cosine(diffusion_steps, noise_shift), the one the
  // model was trained with. A bundle written before the option has none: 1, the plain schedule.
  double noise_shift = 1.0;
  double fps = 20;
  std::vector<std::string> action_names;
  TextVocabulary vocabulary;
  // Set when config.external_text_dim > 0: texts go through this module instead of the
  // trained text encoder (its bytes are stored in the bundle).
  std::shared_ptr<TorchScriptTextEncoder> external_text;
  // Maps a prompt's words that `vocabulary` lacks onto ones it has, through WordNet
  // (core/text/prompt_mapper.h). Set by LoadModelBundle for a bundle with its own text
  // encoder; without WordNet's database it maps nothing (and the loader says so).
  std::shared_ptr<const PromptMapper> prompt_mapper;
  Stae stae{nullptr};
  DynamicEncoder dynamic{nullptr};
  Normalizer normalizer;
  ShapeModel shape;
  BundleBody body;
  torch::Tensor basis;   // [N, k] float32
  std::string training;  // JSON: how the model was made (preset, dataset, steps, losses)
};

absl::Status SaveShapeModel(ShapeModel& model, const std::string& path);
absl::StatusOr<ShapeModel> LoadShapeModel(const std::string& path, const c10::Device& device);

absl::Status SaveModelBundle(ModelBundle& bundle, const std::string& path);
// Loads onto `device` in eval mode.
absl::StatusOr<ModelBundle> LoadModelBundle(const std::string& path, const c10::Device& device);

// FAILED_PRECONDITION naming both hashes unless `mesh` has the bundle body's topology
// (vertex count and faces).
absl::Status CheckBundleTopology(const ModelBundle& bundle, const Mesh& mesh);

// The index of `name` in bundle.action_names; INVALID_ARGUMENT listing the known names.
absl::StatusOr<int> FindAction(const ModelBundle& bundle, absl::string_view name);

}  // namespace smd

#endif  // SMD_CORE_MODEL_MODEL_BUNDLE_H_
