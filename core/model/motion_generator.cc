#include "core/model/motion_generator.h"

#include <algorithm>
#include <cstring>
#include <mutex>

#include <ATen/CPUGeneratorImpl.h>
#include <spdlog/spdlog.h>

#include "absl/strings/str_cat.h"
#include "core/body/body_forward.h"
#include "core/model/root_trajectory.h"
#include "core/motion/clip_grounding.h"
#include "core/motion/foot_locking.h"
#include "core/util/status_macros.h"
#include "core/util/torch_status.h"

namespace smd {

GenerateOptions DefaultGenerateOptions(const ModelBundle& bundle) {
  GenerateOptions options;
  options.sampler = bundle.defaults.sampler;
  options.guidance = bundle.defaults.guidance;
  return options;
}

MotionGenerator::MotionGenerator(ModelBundle* bundle)
    : bundle_(bundle), schedule_(*NoiseSchedule::Cosine(bundle->diffusion_steps, bundle->noise_shift)) {}

absl::StatusOr<torch::Tensor> MotionGenerator::ShapeEmbedding(const Vertices& vertices) {
  SMD_ASSIGN_OR_RETURN(torch::Tensor z, ShapeEmbeddings({vertices}));
  return z[0];
}

absl::StatusOr<torch::Tensor> MotionGenerator::TextEmbedding(const std::string& text) {
  SMD_ASSIGN_OR_RETURN(torch::Tensor z, TextEmbeddings({text}));
  return z[0];
}

absl::StatusOr<torch::Tensor> MotionGenerator::ActionEmbedding(const std::string& action) {
  SMD_ASSIGN_OR_RETURN(torch::Tensor z, ActionEmbeddings({action}));
  return z[0];
}

namespace {

// "[b] " before a batched input's error, nothing for a single input (whose callers name it).
std::string InputPrefix(size_t b, size_t count) { return count == 1 ? "" : absl::StrCat("[", b, "] "); }

}  // namespace

absl::StatusOr<torch::Tensor> MotionGenerator::ShapeEmbeddings(const std::vector<Vertices>& meshes) {
  const int N = bundle_->body.num_vertices();
  for (size_t b = 0; b < meshes.size(); ++b) {
    if (meshes[b].rows() != N) {
      return absl::InvalidArgumentError(absl::StrCat(InputPrefix(b, meshes.size()), "mesh: has ",
                                                     meshes[b].rows(), " vertices; the model's body has ", N));
    }
    if (!meshes[b].allFinite()) {
      return absl::InvalidArgumentError(
          absl::StrCat(InputPrefix(b, meshes.size()), "mesh: has NaN or infinite coordinates"));
    }
  }
  if (meshes.empty()) return absl::InvalidArgumentError("mesh: no meshes to embed");
  torch::Tensor z;
  SMD_RETURN_IF_ERROR(TorchCall("shape embedding", [&] {
    torch::NoGradGuard no_grad;
    const torch::Device device = bundle_->basis.device();
    const int64_t B = static_cast<int64_t>(meshes.size());
    torch::Tensor v = torch::empty({B, N, 3}, torch::kFloat32);
    for (int64_t b = 0; b < B; ++b) {
      std::memcpy(v[b].data_ptr<float>(), meshes[b].data(), sizeof(float) * 3 * N);
    }
    v = v.to(device);
    // Each mesh centred on its regressed pelvis, as the training meshes were.
    torch::Tensor pelvis = bundle_->body.joint_regressor.to(device)[0].matmul(v);  // [B, 3]
    torch::Tensor coefficients = bundle_->basis.t().matmul(v - pelvis.unsqueeze(1));  // [B, k, 3]
    z = bundle_->shape.Embed(coefficients);
  }));
  return z;
}

absl::StatusOr<torch::Tensor> MotionGenerator::TextEmbeddings(const std::vector<std::string>& texts) {
  for (size_t b = 0; b < texts.size(); ++b) {
    if (TokenizeCaption(texts[b]).empty()) {
      return absl::InvalidArgumentError(absl::StrCat(InputPrefix(b, texts.size()), "text: is empty (no words)"));
    }
  }
  if (texts.empty()) return absl::InvalidArgumentError("text: no texts to embed");
  torch::NoGradGuard no_grad;
  if (bundle_->external_text != nullptr) {
    SMD_ASSIGN_OR_RETURN(torch::Tensor features, bundle_->external_text->Encode(texts));
    torch::Tensor z;
    SMD_RETURN_IF_ERROR(TorchCall("text embedding", [&] { z = bundle_->dynamic->ProjectExternal(features); }));
    return z;
  }
  // Token rows padded with kPad (0) to the longest text; the encoder masks padding.
  std::vector<std::vector<int64_t>> ids;
  size_t longest = 1;
  for (const std::string& text : texts) {
    // Words the model never saw stand for the nearest ones it knows (WordNet).
    const std::string mapped = bundle_->prompt_mapper != nullptr ? bundle_->prompt_mapper->Map(text).text : text;
    ids.push_back(bundle_->vocabulary.Encode(mapped, bundle_->config.text_max_tokens));
    longest = std::max(longest, ids.back().size());
  }
  std::vector<int64_t> flat(texts.size() * longest, TextVocabulary::kPad);
  for (size_t b = 0; b < ids.size(); ++b) std::copy(ids[b].begin(), ids[b].end(), flat.begin() + b * longest);
  torch::Tensor z;
  SMD_RETURN_IF_ERROR(TorchCall("text embedding", [&] {
    torch::Tensor tokens = torch::tensor(flat, torch::kInt64)
                               .view({static_cast<int64_t>(texts.size()), static_cast<int64_t>(longest)})
                               .to(bundle_->basis.device());
    z = bundle_->dynamic->EncodeTokens(tokens);
  }));
  return z;
}

absl::StatusOr<torch::Tensor> MotionGenerator::ActionEmbeddings(const std::vector<std::string>& actions) {
  std::vector<int64_t> ids;
  for (size_t b = 0; b < actions.size(); ++b) {
    absl::StatusOr<int> id = FindAction(*bundle_, actions[b]);
    if (!id.ok()) {
      return absl::Status(id.status().code(), absl::StrCat(InputPrefix(b, actions.size()), id.status().message()));
    }
    ids.push_back(*id);
  }
  if (actions.empty()) return absl::InvalidArgumentError("action: no actions to embed");
  torch::Tensor z;
  SMD_RETURN_IF_ERROR(TorchCall("action embedding", [&] {
    torch::NoGradGuard no_grad;
    z = bundle_->dynamic->EncodeActions(torch::tensor(ids, torch::kInt64).to(bundle_->basis.device()));
  }));
  return z;
}

namespace {

std::vector<torch::Tensor> GuidedPredictionsOrThrow(ModelBundle& bundle, const std::vector<DenoiseItem>& items) {
  torch::NoGradGuard no_grad;
  const torch::Device device = items.front().x_t.device();
  int64_t longest = 1;
  for (const DenoiseItem& item : items) longest = std::max(longest, item.x_t.size(0));
  std::vector<std::vector<GuidanceRow>> rows(items.size());
  std::vector<torch::Tensor> x, dynamic, shape, masks;
  std::vector<int64_t> t;
  std::vector<uint8_t> keep_d, keep_s;
  for (size_t i = 0; i < items.size(); ++i) {
    const DenoiseItem& item = items[i];
    const int64_t F = item.x_t.size(0);
    torch::Tensor padded = F == longest ? item.x_t
                                        : torch::cat({item.x_t, item.x_t.new_zeros({longest - F, item.x_t.size(1), 3})});
    torch::Tensor mask = torch::zeros({longest}, torch::TensorOptions().dtype(torch::kBool).device(device));
    mask.slice(0, 0, F).fill_(true);
    rows[i] = GuidanceRows(item.guidance);
    for (const GuidanceRow& row : rows[i]) {
      x.push_back(padded);
      masks.push_back(mask);
      dynamic.push_back(item.dynamic);
      shape.push_back(item.shape);
      t.push_back(item.timestep);
      keep_d.push_back(row.dynamic);
      keep_s.push_back(row.shape);
    }
  }
  auto bools = [&](const std::vector<uint8_t>& v) {
    return torch::tensor(std::vector<int64_t>(v.begin(), v.end())).to(torch::kBool).to(device);
  };
  StaeInput in;
  in.x_t = torch::stack(x);
  in.t = torch::tensor(t, torch::kInt64).to(device);
  in.frame_mask = torch::stack(masks);
  in.dynamic = torch::stack(dynamic);
  in.shape = torch::stack(shape);
  in.keep_dynamic = bools(keep_d);
  in.keep_shape = bools(keep_s);
  torch::Tensor out = bundle.stae->forward(in);  // [rows, longest, k + 2, 3]
  std::vector<torch::Tensor> result;
  int64_t offset = 0;
  for (size_t i = 0; i < items.size(); ++i) {
    const int64_t R = static_cast<int64_t>(rows[i].size());
    torch::Tensor mine = out.slice(0, offset, offset + R).slice(1, 0, items[i].x_t.size(0));
    result.push_back(CombineGuidance(rows[i], mine));
    offset += R;
  }
  return result;
}

}  // namespace

absl::StatusOr<std::vector<torch::Tensor>> GuidedPredictions(ModelBundle& bundle,
                                                             const std::vector<DenoiseItem>& items) {
  if (items.empty()) return absl::InvalidArgumentError("no items to denoise");
  std::vector<torch::Tensor> result;
  SMD_RETURN_IF_ERROR(TorchCall("denoising forward", [&] { result = GuidedPredictionsOrThrow(bundle, items); }));
  return result;
}

absl::StatusOr<torch::Tensor> MotionGenerator::Generate(const torch::Tensor& dynamic,
                                                        const torch::Tensor& shape,
                                                        const GenerateOptions& options) {
  SMD_ASSIGN_OR_RETURN(std::vector<torch::Tensor> x0,
                       GenerateBatch(dynamic.unsqueeze(0), shape.unsqueeze(0), options, {options.seed}));
  return x0[0];
}

absl::StatusOr<std::vector<torch::Tensor>> MotionGenerator::GenerateBatch(const torch::Tensor& dynamic,
                                                                          const torch::Tensor& shape,
                                                                          const GenerateOptions& options,
                                                                          const std::vector<uint64_t>& seeds) {
  if (options.frames < 1 || options.frames > bundle_->config.max_frames) {
    return absl::InvalidArgumentError(absl::StrCat("frames: must be in [1, ",
                                                   bundle_->config.max_frames, "], got ",
                                                   options.frames));
  }
  const int64_t batch = static_cast<int64_t>(seeds.size());
  if (batch == 0 || dynamic.dim() != 2 || shape.dim() != 2 || dynamic.size(0) != batch ||
      shape.size(0) != batch) {
    return absl::InvalidArgumentError(absl::StrCat("GenerateBatch: ", seeds.size(),
                                                   " seeds need [", seeds.size(), ", D] dynamic and shape "
                                                   "conditions, got ", dynamic.dim(), "-D and ", shape.dim(), "-D"));
  }
  SMD_RETURN_IF_ERROR(ValidateGuidance(options.guidance));
  SMD_ASSIGN_OR_RETURN(SamplingPlan plan, SamplingPlan::Create(schedule_, options.sampler));
  torch::NoGradGuard no_grad;
  const torch::Device device = bundle_->basis.device();
  const int64_t rows = bundle_->config.k + 2;
  std::vector<at::Generator> generators;
  for (uint64_t seed : seeds) generators.push_back(at::make_generator<at::CPUGeneratorImpl>(seed));
  // Each motion's noise drawn [1, F, rows, 3] from its own generator (the layout the
  // server's scheduler draws too, so a seed gives the same motion in both), then stacked.
  auto noise = [&] {
    std::vector<torch::Tensor> draws;
    for (at::Generator& g : generators) {
      draws.push_back(torch::randn({1, options.frames, rows, 3}, g, torch::kFloat32)[0]);
    }
    return torch::stack(draws).to(device);
  };
  // The noise draws and sampler updates are LibTorch calls too: whatever they throw is a
  // Status here.
  absl::StatusOr<torch::Tensor> x = absl::InternalError("sampling did not run");
  SMD_RETURN_IF_ERROR(TorchCall("sampling", [&] {
    x = SampleLoop(
        plan, noise(),
        [&](const at::Tensor& x_t, int t) -> absl::StatusOr<at::Tensor> {
          std::vector<DenoiseItem> items;
          for (int64_t b = 0; b < batch; ++b) {
            items.push_back({x_t[b], t, dynamic[b], shape[b], options.guidance});
          }
          SMD_ASSIGN_OR_RETURN(std::vector<torch::Tensor> x0_hat, GuidedPredictions(*bundle_, items));
          return torch::stack(x0_hat);
        },
        noise);
  }));
  SMD_RETURN_IF_ERROR(x.status());
  std::vector<torch::Tensor> motions;
  for (int64_t b = 0; b < batch; ++b) {
    SMD_ASSIGN_OR_RETURN(torch::Tensor x0, DecodeSample(*bundle_, (*x)[b]));
    motions.push_back(std::move(x0));
  }
  return motions;
}

absl::StatusOr<torch::Tensor> DecodeSample(const ModelBundle& bundle, const torch::Tensor& x_n) {
  torch::Tensor x0;
  SMD_RETURN_IF_ERROR(TorchCall("decoding", [&] {
    torch::NoGradGuard no_grad;
    x0 = FromRootVelocity(bundle.normalizer.Denormalize(x_n));
  }));
  return x0;
}

torch::Tensor WorldVertices(const ModelBundle& bundle, const torch::Tensor& x0, int k_prime) {
  torch::NoGradGuard no_grad;
  const int k = bundle.config.k;
  const int kp = k_prime <= 0 ? k : std::min(k_prime, k);
  torch::Tensor coefficients = x0.slice(1, 0, kp);                        // [F, k', 3]
  torch::Tensor canonical = bundle.basis.slice(1, 0, kp).matmul(coefficients);  // [F, N, 3]
  torch::Tensor R = *AxisAngleToMatrix(x0.select(1, k));  // [F, 3, 3]; the shape is right by construction
  torch::Tensor p = x0.select(1, k + 1);                                  // [F, 3]
  return canonical.matmul(R.transpose(1, 2)) + p.unsqueeze(1);
}

torch::Tensor RegressJoints(const ModelBundle& bundle, const torch::Tensor& vertices) {
  return bundle.body.joint_regressor.to(vertices.device()).matmul(vertices);
}

torch::Tensor RestJoints(const ModelBundle& bundle) {
  return RegressJoints(bundle, bundle.body.template_vertices);
}

namespace {

// [R, ...] -> the [R, numel / R] float32 rows of a MeshMotion field.
MeshMotion::Rows ToRows(const torch::Tensor& t) {
  torch::Tensor c = t.to(torch::kCPU).to(torch::kFloat32).contiguous();
  const int64_t r = c.size(0);
  return MeshMotion::Rows(Eigen::Map<const MeshMotion::Rows>(c.data_ptr<float>(), r, c.numel() / r));
}

}  // namespace

torch::Tensor MotionRows(const ModelBundle& bundle, const MeshMotion& motion) {
  torch::NoGradGuard no_grad;
  const int64_t F = motion.num_frames(), N = motion.num_vertices();
  const torch::Device device = bundle.basis.device();
  auto tensor = [&](const MeshMotion::Rows& rows, std::vector<int64_t> shape) {
    return torch::from_blob(const_cast<float*>(rows.data()), shape, torch::kFloat32).to(device, /*non_blocking=*/false, /*copy=*/true);
  };
  torch::Tensor v = tensor(motion.vertices, {F, N, 3});
  torch::Tensor rotation = tensor(motion.root_rotation, {F, 3});
  torch::Tensor p = tensor(motion.root_translation, {F, 3});
  torch::Tensor R = *AxisAngleToMatrix(rotation);              // [F, 3, 3]
  torch::Tensor canonical = (v - p.unsqueeze(1)).matmul(R);  // undoes V = (U C) R^T + p
  torch::Tensor coefficients = bundle.basis.t().matmul(canonical);  // [F, k, 3]
  return torch::cat({coefficients, rotation.unsqueeze(1), p.unsqueeze(1)}, 1);
}

void ProjectOntoBasis(const ModelBundle& bundle, MeshMotion* motion) {
  torch::NoGradGuard no_grad;
  torch::Tensor vertices = WorldVertices(bundle, MotionRows(bundle, *motion));
  torch::Tensor joints = RegressJoints(bundle, vertices);
  motion->vertices = ToRows(vertices);
  motion->joints = ToRows(joints);
}

MeshMotion ToMeshMotion(const ModelBundle& bundle, const torch::Tensor& x0, int k_prime) {
  torch::NoGradGuard no_grad;
  const int k = bundle.config.k;
  torch::Tensor vertices = WorldVertices(bundle, x0, k_prime);
  torch::Tensor joints = RegressJoints(bundle, vertices);
  MeshMotion m;
  m.fps = bundle.fps;
  m.vertices = ToRows(vertices);
  m.joints = ToRows(joints);
  m.root_rotation = ToRows(x0.select(1, k));
  m.root_translation = ToRows(x0.select(1, k + 1));
  m.faces = bundle.body.TemplateMesh().faces;
  m.parents = bundle.body.parents;
  m.joint_names = bundle.body.joint_names;
  m.rest_joints = ToRows(RestJoints(bundle).unsqueeze(0));  // [1, J * 3]
  return m;
}

}  // namespace smd

namespace smd {

namespace {

absl::StatusOr<MeshMotion> FinishedMeshMotionOrThrow(const ModelBundle& bundle, const torch::Tensor& x0,
                                                     int k_prime) {
  MeshMotion motion = ToMeshMotion(bundle, x0, k_prime);
  SMD_RETURN_IF_ERROR(GroundMeshMotion({}, &motion).status());
  absl::StatusOr<LegRig> legs = bundle.body.Legs();
  if (!legs.ok()) {
    // A bundle without skinning weights or legs still generates: grounded, feet not held.
    static std::once_flag warned;
    std::call_once(warned, [&] { spdlog::warn("feet are not locked: {}", std::string(legs.status().message())); });
    return motion;
  }
  SMD_RETURN_IF_ERROR(LockPlantedFeet({}, *legs, &motion).status());
  ProjectOntoBasis(bundle, &motion);
  return motion;
}

}  // namespace

absl::StatusOr<MeshMotion> FinishedMeshMotion(const ModelBundle& bundle, const torch::Tensor& x0,
                                              int k_prime) {
  absl::StatusOr<MeshMotion> motion = absl::InternalError("finishing did not run");
  SMD_RETURN_IF_ERROR(TorchCall("finishing the motion", [&] { motion = FinishedMeshMotionOrThrow(bundle, x0, k_prime); }));
  return motion;
}

}  // namespace smd
