// `smd generate`: a motion from the bundled (or any) model, offline, no server.
//
//   smd generate --model models/smd-default.smdmodel --mesh body.obj
//                --text "a person walks forward" --frames 60 --seed 1 --out out/walk/
//   smd generate ... --action jump --sampler ddpm --steps 100 --out out/jump.glb
//
// Output: a .glb, an .npz, a .bvh or an OBJ sequence (core/export/motion_export.h), in
// world space with the root rotation and translation re-applied, and the feet put on
// the ground and held still at their contacts (FinishedMeshMotion in
// core/model/motion_generator.h).
#include <ATen/Parallel.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/export/motion_export.h"
#include "core/geometry/mesh_io.h"
#include "core/model/model_bundle.h"
#include "core/model/motion_generator.h"
#include "core/text/prompt_check.h"
#include "core/util/device.h"
#include "core/util/status_macros.h"
#include "spdlog/spdlog.h"
#include "tools/smd/commands.h"

namespace smd::tools {
namespace {

struct GenerateArgs {
  std::string model = "models/smd-default.smdmodel";
  std::string mesh;  // empty: the model body's template
  std::string text, action;
  int frames = 60;
  double seconds = 0;
  uint64_t seed = 0;
  // Empty, 0 and negative: the bundle's own defaults (ModelBundle::defaults).
  std::string sampler;
  int steps = 0;
  float guidance_dynamic = -1, guidance_shape = -1;
  int k_prime = 0;
  std::string out;
  std::string device = "cpu";
};

absl::Status RunGenerate(const GenerateArgs& args) {
  if (args.out.empty()) return absl::InvalidArgumentError(absl::StrCat("--out is required: ", kMotionOutputHelp));
  if (args.text.empty() == args.action.empty()) {
    return absl::InvalidArgumentError("give exactly one of --text and --action");
  }
  SMD_ASSIGN_OR_RETURN(c10::Device device, ParseDevice(args.device));
  SMD_ASSIGN_OR_RETURN(ModelBundle bundle, LoadModelBundle(args.model, device));
  Mesh mesh;
  if (args.mesh.empty()) {
    mesh = bundle.body.TemplateMesh();
  } else {
    SMD_ASSIGN_OR_RETURN(mesh, ReadMesh(args.mesh));
    absl::Status topology = CheckBundleTopology(bundle, mesh);
    if (!topology.ok()) return absl::InvalidArgumentError(absl::StrCat(args.mesh, ": ", topology.message()));
  }
  GenerateOptions options = DefaultGenerateOptions(bundle);
  options.frames = args.seconds > 0 ? static_cast<int>(std::lround(args.seconds * bundle.fps)) : args.frames;
  options.seed = args.seed;
  SMD_RETURN_IF_ERROR(OverrideSampling(args.sampler, args.steps, args.guidance_dynamic, args.guidance_shape, &options));

  MotionGenerator generator(&bundle);
  const auto start = std::chrono::steady_clock::now();
  SMD_ASSIGN_OR_RETURN(torch::Tensor z_s, generator.ShapeEmbedding(mesh.vertices));
  torch::Tensor z_d;
  if (!args.text.empty()) {
    // As the server's request check says it (core/text/prompt_check.h); an external text
    // encoder reads every word, so there is nothing to check.
    if (bundle.prompt_mapper != nullptr && bundle.external_text == nullptr) {
      absl::StatusOr<std::vector<std::string>> warnings = CheckPrompt(
          args.text, *bundle.prompt_mapper, bundle.vocabulary.words().size(), bundle.config.text_max_tokens);
      if (!warnings.ok()) return absl::InvalidArgumentError(absl::StrCat("--text: ", warnings.status().message()));
      for (const std::string& w : *warnings) spdlog::warn("text: {}", w);
    }
    SMD_ASSIGN_OR_RETURN(z_d, generator.TextEmbedding(args.text));
  } else {
    SMD_ASSIGN_OR_RETURN(z_d, generator.ActionEmbedding(args.action));
  }
  SMD_ASSIGN_OR_RETURN(torch::Tensor x0, generator.Generate(z_d, z_s, options));
  // The model's feet float, sink and slide by a few cm (docs/MODEL.md): planted feet are
  // put on the ground and held still by shifting the body, leaving the pose alone.
  SMD_ASSIGN_OR_RETURN(MeshMotion motion, FinishedMeshMotion(bundle, x0, args.k_prime));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  SMD_RETURN_IF_ERROR(WriteMotion(motion, args.out));
  std::printf("generated %d frames at %.0f fps (%s-%d, guidance %.2f/%.2f, seed %llu) in %.2f s -> %s\n",
              motion.num_frames(), motion.fps, SamplerKindName(options.sampler.kind), options.sampler.steps,
              options.guidance.dynamic, options.guidance.shape,
              static_cast<unsigned long long>(args.seed), seconds, args.out.c_str());
  return absl::OkStatus();
}

}  // namespace

absl::Status OverrideSampling(const std::string& sampler, int steps, float guidance_dynamic,
                              float guidance_shape, GenerateOptions* options) {
  if (!sampler.empty()) {
    absl::StatusOr<SamplerKind> kind = ParseSamplerKind(sampler);
    if (!kind.ok()) return absl::InvalidArgumentError(absl::StrCat("--sampler: ", kind.status().message()));
    options->sampler.kind = *kind;
  }
  if (steps != 0) options->sampler.steps = steps;
  if (guidance_dynamic >= 0) options->guidance.dynamic = guidance_dynamic;
  if (guidance_shape >= 0) options->guidance.shape = guidance_shape;
  return absl::OkStatus();
}

void AddGenerateCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* cmd = app.add_subcommand("generate", "generate a motion with a trained model");
  cmd->add_option("--model", args->model, "model bundle (.smdmodel)")->capture_default_str();
  cmd->add_option("--mesh", args->mesh, "target body mesh (.obj/.ply) in the model's topology, any pose; default: the model body's template");
  cmd->add_option("--text", args->text, "what the body does, e.g. \"a person walks forward\"");
  cmd->add_option("--action", args->action, "an action class instead of a text");
  cmd->add_option("--frames", args->frames, "motion length in frames")->capture_default_str();
  cmd->add_option("--seconds", args->seconds, "motion length in seconds (overrides --frames)");
  cmd->add_option("--seed", args->seed, "seed: same inputs and seed, same motion")->capture_default_str();
  cmd->add_option("--sampler", args->sampler, "ddpm|ddim; default: the model's (ddim for the bundled one)")->check(CLI::IsMember({"ddpm", "ddim"}));
  cmd->add_option("--steps", args->steps, "denoising steps (<= the model's T); default: the model's (50 for the bundled one)");
  cmd->add_option("--guidance-dynamic", args->guidance_dynamic, "s_d, text/action guidance; default: the model's (1.5 for the bundled one)");
  cmd->add_option("--guidance-shape", args->guidance_shape, "s_s, shape guidance; default: the model's (0.7 for the bundled one)");
  cmd->add_option("--k-prime", args->k_prime, "decode with only the first k' coefficients (level of detail)");
  cmd->add_option("--out", args->out, kMotionOutputHelp)->required();
  cmd->add_option("--device", args->device, "cpu, cuda or cuda:N")->capture_default_str();
  cmd->callback([args, exit_code] { ReportStatus(RunGenerate(*args), exit_code); });
}

}  // namespace smd::tools
