#include "core/model/motion_generator.h"

#include <mutex>

#include <ATen/CPUGeneratorImpl.h>
#include <spdlog/spdlog.h>

#include "absl/strings/str_cat.h"
#include "core/body/body_forward.h"
#include "core/model/root_trajectory.h"
#include "core/motion/clip_grounding.h"
#include "core/motion/foot_locking.h"
#include "core/util/status_macros.h"

namespace smd {

MotionGenerator::MotionGenerator(ModelBundle* bundle)
    : bundle_(bundle), schedule_(*NoiseSchedule::Cosine(bundle->diffusion_steps)) {}

absl::StatusOr<torch::Tensor> MotionGenerator::ShapeEmbedding(const Vertices& vertices) {
  const int N = bundle_->body.num_vertices();
  if (vertices.rows() != N) {
    return absl::InvalidArgumentError(absl::StrCat("mesh: has ", vertices.rows(),
                                                   " vertices; the model's body has ", N));
  }
  if (!vertices.allFinite()) {
    return absl::InvalidArgumentError("mesh: has NaN or infinite coordinates");
  }
  torch::NoGradGuard no_grad;
  const torch::Device device = bundle_->basis.device();
  torch::Tensor v = torch::from_blob(const_cast<float*>(vertices.data()), {N, 3}, torch::kFloat32)
                        .to(device);
  torch::Tensor pelvis = bundle_->body.joint_regressor.to(device)[0].matmul(v);  // [3]
  torch::Tensor coefficients = bundle_->basis.t().matmul(v - pelvis);          // [k, 3]
  return bundle_->shape.Embed(coefficients.unsqueeze(0))[0];
}

absl::StatusOr<torch::Tensor> MotionGenerator::TextEmbedding(const std::string& text) {
  if (TokenizeCaption(text).empty()) {
    return absl::InvalidArgumentError("text: is empty (no words)");
  }
  torch::NoGradGuard no_grad;
  if (bundle_->external_text != nullptr) {
    SMD_ASSIGN_OR_RETURN(torch::Tensor features, bundle_->external_text->Encode({text}));
    return bundle_->dynamic->ProjectExternal(features)[0];
  }
  std::vector<int64_t> ids = bundle_->vocabulary.Encode(text, bundle_->config.text_max_tokens);
  torch::Tensor tokens =
      torch::tensor(ids, torch::kInt64).unsqueeze(0).to(bundle_->basis.device());
  return bundle_->dynamic->EncodeTokens(tokens)[0];
}

absl::StatusOr<torch::Tensor> MotionGenerator::ActionEmbedding(const std::string& action) {
  SMD_ASSIGN_OR_RETURN(int id, FindAction(*bundle_, action));
  torch::NoGradGuard no_grad;
  torch::Tensor ids = torch::tensor({static_cast<int64_t>(id)}, torch::kInt64)
                          .to(bundle_->basis.device());
  return bundle_->dynamic->EncodeActions(ids)[0];
}

std::vector<torch::Tensor> GuidedPredictions(ModelBundle& bundle,
                                             const std::vector<DenoiseItem>& items) {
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

absl::StatusOr<torch::Tensor> MotionGenerator::Generate(const torch::Tensor& dynamic,
                                                        const torch::Tensor& shape,
                                                        const GenerateOptions& options) {
  if (options.frames < 1 || options.frames > bundle_->config.max_frames) {
    return absl::InvalidArgumentError(absl::StrCat("frames: must be in [1, ",
                                                   bundle_->config.max_frames, "], got ",
                                                   options.frames));
  }
  SMD_RETURN_IF_ERROR(ValidateGuidance(options.guidance));
  SMD_ASSIGN_OR_RETURN(SamplingPlan plan, SamplingPlan::Create(schedule_, options.sampler));
  torch::NoGradGuard no_grad;
  const torch::Device device = bundle_->basis.device();
  const int64_t rows = bundle_->config.k + 2;
  at::Generator generator = at::make_generator<at::CPUGeneratorImpl>(options.seed);
  // Drawn [1, F, rows, 3] (the layout the server's scheduler draws too, so a seed gives the
  // same motion in both).
  auto noise = [&] {
    return torch::randn({1, options.frames, rows, 3}, generator, torch::kFloat32)[0].to(device);
  };
  SMD_ASSIGN_OR_RETURN(
      torch::Tensor x,
      SampleLoop(
          plan, noise(),
          [&](const at::Tensor& x_t, int t) -> absl::StatusOr<at::Tensor> {
            return GuidedPredictions(*bundle_, {{x_t, t, dynamic, shape, options.guidance}})[0];
          },
          noise));
  return DecodeSample(*bundle_, x);
}

torch::Tensor DecodeSample(const ModelBundle& bundle, const torch::Tensor& x_n) {
  return FromRootVelocity(bundle.normalizer.Denormalize(x_n));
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

absl::StatusOr<MeshMotion> FinishedMeshMotion(const ModelBundle& bundle, const torch::Tensor& x0,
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

}  // namespace smd
