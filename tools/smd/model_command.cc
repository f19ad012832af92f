// `smd model defaults`: shows, or sets, how a model bundle samples when a caller does not
// say (GenerationDefaults in core/model/model_bundle.h): the server, smd-client, smd
// generate and smd eval all read them from the bundle.
//
//   smd model defaults --model models/smd-default.smdmodel
//   smd model defaults --model models/smd-default.smdmodel --sampler ddim --steps 50
//                      --guidance-dynamic 1.5 --guidance-shape 0.7
//
// The defaults are chosen from `smd eval motion`'s guidance grid (docs/EVAL.md), so they
// are set after training, on the finished bundle. Setting them rewrites the bundle
// atomically (a reader sees the old file or the new one) with the same weights.
#include <cstdio>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "core/diffusion/guidance.h"
#include "core/diffusion/sampler.h"
#include "core/model/model_bundle.h"
#include "core/model/motion_generator.h"
#include "core/util/status_macros.h"
#include "tools/smd/commands.h"

namespace smd::tools {
namespace {

struct ModelDefaultsArgs {
  std::string model = "models/smd-default.smdmodel";
  // Empty, 0 and negative: keep the bundle's value.
  std::string sampler;
  int steps = 0;
  float guidance_dynamic = -1, guidance_shape = -1;
};

void PrintDefaults(const std::string& path, const GenerationDefaults& d) {
  std::printf("%s: sampler %s-%d, guidance s_d %.3g, s_s %.3g\n", path.c_str(),
              SamplerKindName(d.sampler.kind), d.sampler.steps, d.guidance.dynamic,
              d.guidance.shape);
}

absl::Status RunModelDefaults(const ModelDefaultsArgs& args) {
  SMD_ASSIGN_OR_RETURN(ModelBundle bundle, LoadModelBundle(args.model, c10::Device(c10::kCPU)));
  const bool change = !args.sampler.empty() || args.steps != 0 || args.guidance_dynamic >= 0 ||
                      args.guidance_shape >= 0;
  if (!change) {
    PrintDefaults(args.model, bundle.defaults);
    return absl::OkStatus();
  }
  GenerateOptions options = DefaultGenerateOptions(bundle);
  SMD_RETURN_IF_ERROR(OverrideSampling(args.sampler, args.steps, args.guidance_dynamic,
                                       args.guidance_shape, &options));
  // Refused here rather than written: LoadModelBundle would refuse the bundle afterwards.
  if (options.sampler.steps < 1 || options.sampler.steps > bundle.diffusion_steps) {
    return absl::InvalidArgumentError(absl::StrCat("--steps ", options.sampler.steps,
                                                   " is outside [1, ", bundle.diffusion_steps,
                                                   "] (the model's diffusion steps)"));
  }
  if (absl::Status g = ValidateGuidance(options.guidance); !g.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("--guidance-*: ", g.message()));
  }
  bundle.defaults.sampler = options.sampler;
  bundle.defaults.guidance = options.guidance;
  SMD_RETURN_IF_ERROR(SaveModelBundle(bundle, args.model));
  PrintDefaults(args.model, bundle.defaults);
  return absl::OkStatus();
}

}  // namespace

void AddModelCommand(CLI::App& app, int* exit_code) {
  CLI::App* model = app.add_subcommand("model", "inspect and adjust a model bundle");
  model->require_subcommand(1);
  auto args = std::make_shared<ModelDefaultsArgs>();
  CLI::App* cmd = model->add_subcommand(
      "defaults", "show the bundle's default sampler and guidance scales, or set them");
  cmd->add_option("--model", args->model, "model bundle (.smdmodel)")->capture_default_str();
  cmd->add_option("--sampler", args->sampler, "ddpm|ddim")->check(CLI::IsMember({"ddpm", "ddim"}));
  cmd->add_option("--steps", args->steps, "denoising steps (<= the model's T)");
  cmd->add_option("--guidance-dynamic", args->guidance_dynamic, "s_d, text/action guidance");
  cmd->add_option("--guidance-shape", args->guidance_shape, "s_s, shape guidance");
  cmd->callback([args, exit_code] { ReportStatus(RunModelDefaults(*args), exit_code); });
}

}  // namespace smd::tools
