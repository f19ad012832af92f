// `smd eval denoise`: does a model keep a motion's pace while it denoises? For real crops of
// one action from a dataset split, the forward speed of the model's guided x0 prediction
//   - from the crops noised to t (what training shows the model), and
//   - along the sampler's own path from pure noise (what generation shows it),
// at a few noise levels, beside the crops' own speed.
//
//   smd eval denoise --model A.smdmodel --model B.smdmodel --dataset out/data --action walk
//
// Why: a model whose prediction is right on noised data but slows down along its own path
// walks on the spot although every training loss looks fine (docs/MODEL.md, "Why the
// trial model did not travel"); `smd eval shape` only sees the end of the path.
//
// Which rows set the pace: at each level the command also predicts from the sampler path's
// x_t with its two root rows (rotation, velocity) taken from the noised crops' x_t at the
// same t, and from the noised crops' x_t with the path's root rows. A prediction that
// follows the mesh rows (the body's pose) rather than the root rows shows that the model
// reads its pace from the pose, so a path whose early poses are blurred, without a gait,
// slows down whatever its root rows say.
//
// Speed: the mean over crops and frames of the root velocity row's forward (+Z) component
// in the heading frame (core/model/root_trajectory.h), in m/s. Every crop starts facing +Z
// (MotionTrainingSet). Seeded: the same flags give the same numbers.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <ATen/CPUGeneratorImpl.h>
#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/data/dataset_format.h"
#include "core/diffusion/sampler.h"
#include "core/model/model_bundle.h"
#include "core/model/motion_generator.h"
#include "core/model/root_trajectory.h"
#include "core/train/motion_training_set.h"
#include "core/util/device.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"
#include "tools/smd/commands.h"

namespace smd::tools {
namespace {

struct DenoiseArgs {
  std::vector<std::string> models;
  std::string dataset;
  std::string split = "val";
  std::string action = "walk";
  int crops = 32;
  int frames = 80;
  std::string sampler;
  int steps = 0;
  float guidance_dynamic = -1;
  float guidance_shape = -1;
  uint64_t seed = 1;
  std::string json;
  std::string device = "cpu";
};

// Noise levels reported, as fractions of T (1 = pure noise).
constexpr double kLevels[] = {1.0, 0.9, 0.8, 0.6, 0.4, 0.2, 0.05};

// Forward speed (m/s) of normalised rows [B, F, k + 2, 3] in the velocity form.
double ForwardSpeed(const ModelBundle& bundle, const torch::Tensor& x_n) {
  const int k = bundle.config.k;
  torch::Tensor rows = bundle.normalizer.Denormalize(x_n);
  return rows.select(2, k + 1).select(2, 2).slice(1, 1).mean().item<double>() * bundle.fps;
}

// `count` crops of `frames` frames of the action, drawn with `seed`, and each crop's
// subject's T-pose shape embedding. FAILED_PRECONDITION if the split has too few.
absl::Status DrawCrops(const MotionTrainingSet& set, ModelBundle& bundle,
                       const std::vector<std::string>& names, int action_id, int count,
                       int frames, uint64_t seed, const std::string& where, torch::Tensor* x0,
                       torch::Tensor* shapes) {
  std::mt19937_64 rng(seed);
  std::vector<torch::Tensor> rows, z;
  for (int tries = 0; static_cast<int>(rows.size()) < count; ++tries) {
    if (tries > 200 * count) {
      return absl::FailedPreconditionError(absl::StrCat(
          where, ": found ", rows.size(), " of ", count, " crops of ", frames,
          " frames of ", names[action_id], "; use another split or fewer --crops / --frames"));
    }
    MotionBatch mb = set.SampleBatch(rng, 1, frames, frames);
    if (mb.action[0].item<int64_t>() != action_id || mb.mask.sum().item<int64_t>() < frames) continue;
    rows.push_back(mb.x0[0]);
    const TrainingSubject& s = set.subjects()[mb.subject[0]];
    z.push_back(bundle.shape.Embed(s.tpose.unsqueeze(0).to(bundle.basis.device()))[0]);
  }
  *x0 = torch::stack(rows).to(bundle.basis.device());
  *shapes = torch::stack(z);
  return absl::OkStatus();
}

// `mesh_from` [B, F, k + 2, 3] with its root rows (k, k + 1) taken from `root_from`.
torch::Tensor WithRootRows(const torch::Tensor& mesh_from, const torch::Tensor& root_from, int k) {
  return torch::cat({mesh_from.slice(2, 0, k), root_from.slice(2, k)}, 2);
}

// The guided x0 prediction [B, F, k + 2, 3] of every crop at timestep t.
absl::StatusOr<torch::Tensor> Guided(ModelBundle& bundle, const torch::Tensor& x_t, int t,
                                     const torch::Tensor& dynamic, const torch::Tensor& shapes,
                                     const GuidanceScales& guidance) {
  std::vector<DenoiseItem> items;
  for (int64_t b = 0; b < x_t.size(0); ++b) {
    items.push_back({x_t[b], t, dynamic, shapes[b], guidance});
  }
  SMD_ASSIGN_OR_RETURN(std::vector<torch::Tensor> x0, GuidedPredictions(bundle, items));
  return torch::stack(x0);
}

absl::Status RunDenoise(const DenoiseArgs& args) {
  SMD_ASSIGN_OR_RETURN(c10::Device device, ParseDevice(args.device));
  SMD_ASSIGN_OR_RETURN(Dataset dataset, OpenDataset(args.dataset));
  const std::vector<std::string>& names = dataset.manifest().action_names;
  const auto found = std::find(names.begin(), names.end(), args.action);
  if (found == names.end()) {
    return absl::InvalidArgumentError(absl::StrCat("--action: the dataset ", args.dataset,
                                                   " has no action \"", args.action, "\""));
  }
  const int action_id = static_cast<int>(found - names.begin());
  const std::string where = absl::StrCat(args.dataset, " (", args.split, " split)");
  nlohmann::json report = nlohmann::json::array();
  std::printf("forward speed of the guided x0 prediction (m/s), %d %s crops of %d frames of %s\n",
              args.crops, args.split.c_str(), args.frames, args.action.c_str());
  // The split, read once for every model of the same k (models compared usually share it).
  std::optional<MotionTrainingSet> set;
  for (const std::string& path : args.models) {
    SMD_ASSIGN_OR_RETURN(ModelBundle bundle, LoadModelBundle(path, device));
    SMD_RETURN_IF_ERROR(FindAction(bundle, args.action).status());
    GenerateOptions options = DefaultGenerateOptions(bundle);
    SMD_RETURN_IF_ERROR(OverrideSampling(args.sampler, args.steps, args.guidance_dynamic,
                                         args.guidance_shape, &options));
    if (!set.has_value() || set->k() != bundle.config.k) {
      SMD_ASSIGN_OR_RETURN(set, MotionTrainingSet::Load(dataset, args.split, bundle.config.k));
    }
    torch::NoGradGuard no_grad;
    torch::Tensor x0, shapes;
    SMD_RETURN_IF_ERROR(DrawCrops(*set, bundle, names, action_id, args.crops, args.frames, args.seed, where, &x0, &shapes));
    MotionGenerator generator(&bundle);
    SMD_ASSIGN_OR_RETURN(torch::Tensor dynamic, generator.ActionEmbedding(args.action));
    const NoiseSchedule& schedule = generator.schedule();
    const int T = schedule.num_steps();
    torch::Tensor x0_n = bundle.normalizer.Normalize(ToRootVelocity(x0));
    const int64_t B = x0_n.size(0);

    std::vector<double> noised, along, path_data_root, data_path_root;
    std::vector<int> levels;
    std::vector<torch::Tensor> noised_x, path_x;  // x_t at each level
    for (double level : kLevels) {
      const int t = std::max(1, static_cast<int>(level * T + 0.5));
      levels.push_back(t);
      at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(args.seed + t);
      torch::Tensor noise = torch::randn(x0_n.sizes(), gen, torch::kFloat32).to(x0_n.device());
      torch::Tensor x_t = schedule.QSample(x0_n, torch::full({B}, t, torch::kInt64).to(x0_n.device()), noise);
      SMD_ASSIGN_OR_RETURN(torch::Tensor pred, Guided(bundle, x_t, t, dynamic, shapes, options.guidance));
      noised.push_back(ForwardSpeed(bundle, pred));
      noised_x.push_back(x_t);
    }
    // The sampler's path: the prediction at the first step at or below each level.
    SMD_ASSIGN_OR_RETURN(SamplingPlan plan, SamplingPlan::Create(schedule, options.sampler));
    at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(args.seed);
    torch::Tensor x = torch::randn(x0_n.sizes(), gen, torch::kFloat32).to(x0_n.device());
    size_t next = 0;
    for (int i = 0; i < plan.num_steps(); ++i) {
      const int t = plan.timestep(i);
      SMD_ASSIGN_OR_RETURN(torch::Tensor pred, Guided(bundle, x, t, dynamic, shapes, options.guidance));
      while (next < levels.size() && (t <= levels[next] || i + 1 == plan.num_steps())) {
        along.push_back(ForwardSpeed(bundle, pred));
        path_x.push_back(x);
        ++next;
      }
      torch::Tensor noise;
      if (plan.NeedsNoise(i)) noise = torch::randn(x.sizes(), gen, torch::kFloat32).to(x.device());
      x = plan.Step(i, x, pred, noise);
    }
    const int k = bundle.config.k;
    for (size_t l = 0; l < levels.size(); ++l) {
      SMD_ASSIGN_OR_RETURN(torch::Tensor a, Guided(bundle, WithRootRows(path_x[l], noised_x[l], k), levels[l],
                                                   dynamic, shapes, options.guidance));
      SMD_ASSIGN_OR_RETURN(torch::Tensor b, Guided(bundle, WithRootRows(noised_x[l], path_x[l], k), levels[l],
                                                   dynamic, shapes, options.guidance));
      path_data_root.push_back(ForwardSpeed(bundle, a));
      data_path_root.push_back(ForwardSpeed(bundle, b));
    }
    const double data = ForwardSpeed(bundle, x0_n);
    std::printf("\nmodel: %s (%s-%d, guidance %.2f/%.2f); the crops: %.2f\n", path.c_str(),
                SamplerKindName(options.sampler.kind), options.sampler.steps,
                options.guidance.dynamic, options.guidance.shape, data);
    std::string header = "  t                           ", a = "  noised data                 ",
                b = "  sampler path                ", c = "  path, noised data's root    ",
                d = "  noised data, path's root    ";
    for (size_t l = 0; l < levels.size(); ++l) {
      absl::StrAppend(&header, absl::StrFormat("%6d", levels[l]));
      absl::StrAppend(&a, absl::StrFormat("%6.2f", noised[l]));
      absl::StrAppend(&b, absl::StrFormat("%6.2f", along[l]));
      absl::StrAppend(&c, absl::StrFormat("%6.2f", path_data_root[l]));
      absl::StrAppend(&d, absl::StrFormat("%6.2f", data_path_root[l]));
    }
    std::printf("%s\n%s\n%s\n%s\n%s\n", header.c_str(), a.c_str(), b.c_str(), c.c_str(), d.c_str());
    report.push_back({{"model", path},
                      {"sampler", SamplerKindName(options.sampler.kind)},
                      {"steps", options.sampler.steps},
                      {"guidance", {options.guidance.dynamic, options.guidance.shape}},
                      {"crops_speed", data},
                      {"timesteps", levels},
                      {"noised_data_speed", noised},
                      {"sampler_path_speed", along},
                      {"path_with_noised_root_speed", path_data_root},
                      {"noised_with_path_root_speed", data_path_root}});
  }
  if (!args.json.empty()) {
    nlohmann::json j = {{"dataset", args.dataset}, {"split", args.split}, {"action", args.action},
                        {"crops", args.crops}, {"frames", args.frames}, {"seed", args.seed},
                        {"models", report}};
    SMD_RETURN_IF_ERROR(WriteFileAtomically(args.json, j.dump(2) + "\n"));
  }
  return absl::OkStatus();
}

}  // namespace

void AddEvalDenoiseCommand(CLI::App& eval, int* exit_code) {
  auto args = std::make_shared<DenoiseArgs>();
  CLI::App* cmd = eval.add_subcommand(
      "denoise", "does a model keep real motion's pace, from noised data and along its own sampling path");
  cmd->add_option("--model", args->models, "model bundle (repeat to compare)")->required();
  cmd->add_option("--dataset", args->dataset, "dataset directory (smd data build)")->required();
  cmd->add_option("--split", args->split, "train, val or test")->capture_default_str();
  cmd->add_option("--action", args->action, "action of the crops")->capture_default_str();
  cmd->add_option("--crops", args->crops, "crops to denoise")->capture_default_str()->check(CLI::Range(1, 1024));
  cmd->add_option("--frames", args->frames, "frames per crop")->capture_default_str()->check(CLI::Range(2, 1000));
  cmd->add_option("--sampler", args->sampler, "ddpm|ddim; default: the model's")->check(CLI::IsMember({"ddpm", "ddim"}));
  cmd->add_option("--steps", args->steps, "denoising steps; default: the model's");
  cmd->add_option("--guidance-dynamic", args->guidance_dynamic, "s_d; default: the model's");
  cmd->add_option("--guidance-shape", args->guidance_shape, "s_s; default: the model's");
  cmd->add_option("--seed", args->seed, "seed")->capture_default_str();
  cmd->add_option("--json", args->json, "also write the results as JSON");
  cmd->add_option("--device", args->device, "cpu, cuda or cuda:N")->capture_default_str();
  cmd->callback([args, exit_code] { ReportStatus(RunDenoise(*args), exit_code); });
}

}  // namespace smd::tools
