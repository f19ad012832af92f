// `smd eval shape`: how good a model is, in the paper's terms (§4): shape consistency of the
// generated meshes (core/eval/shape_consistency.h) and their physical plausibility
// (core/eval/physical_metrics.h), over motions generated for bodies the model never saw.
//
//   smd eval shape --model models/smd-default.smdmodel --sequences 40
//
// Targets: `--bodies` procedural bodies with shapes drawn from seeds the training data did
// not use, each in `--poses` poses (the first a T-pose, the others random), so the shape
// encoder sees targets in arbitrary poses as in the paper. Conditions cycle through the
// model's actions. Everything is seeded: the same flags give the same numbers.
//
// Shape consistency is also measured on real motion: for each generated sequence, the
// procedural motion library's own clip of that action on that body, through the same
// shape autoencoder (core/eval/reference_motion.h): what a perfect generator would score.
// That clip's ground speed is reported next to the generated motion's
// (core/eval/ground_speed.h; foot locking bends the legs and leaves the root, so it does
// not change the speed), with how far foot locking had to move the feet.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "core/body/body_forward.h"
#include "core/body/poses.h"
#include "core/body/procedural_body.h"
#include "core/eval/ground_speed.h"
#include "core/eval/physical_metrics.h"
#include "core/eval/reference_motion.h"
#include "core/eval/shape_consistency.h"
#include "core/model/model_bundle.h"
#include "core/model/motion_generator.h"
#include "core/motion/clip_grounding.h"
#include "core/motion/foot_locking.h"
#include "core/util/device.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"
#include "spdlog/spdlog.h"
#include "tools/smd/commands.h"

namespace smd::tools {
namespace {

struct EvalArgs {
  std::string model = "models/smd-default.smdmodel";
  int sequences = 40;
  int bodies = 20;
  int poses = 5;
  int frames = 60;
  // Empty, 0 and negative: the bundle's own defaults (ModelBundle::defaults).
  std::string sampler;
  int steps = 0;
  float guidance_dynamic = -1, guidance_shape = -1;
  uint32_t seed = 1;
  std::vector<std::string> actions;  // empty: all of the model's
  std::string json;
  std::string device = "cpu";
};

struct PhysicalSums {
  double penetration = 0, floating = 0, skating = 0, max_penetration = 0;
  int count = 0;
  void Add(const PhysicalMetrics& m) {
    penetration += m.penetration_mm;
    floating += m.floating_mm;
    skating += m.skating_mm;
    max_penetration = std::max(max_penetration, m.max_penetration_mm);
    ++count;
  }
  nlohmann::json Json() const {
    const double n = std::max(1, count);
    return {{"sequences", count}, {"penetration_mm", penetration / n}, {"floating_mm", floating / n},
            {"skating_mm", skating / n}, {"max_penetration_mm", max_penetration}};
  }
};

// Ground speeds (m/s) of one action's sequences: the model's output (foot locking
// bends the legs and keeps the root), and the real clips of that action on the same bodies.
struct SpeedSums {
  double raw = 0, real = 0;
  int count = 0;
  double Mean(double sum) const { return sum / std::max(1, count); }
  nlohmann::json Json() const { return {{"generated", Mean(raw)}, {"real", Mean(real)}}; }
};

// How far foot locking moved the feet, over all sequences.
struct LockSums {
  double correction = 0;  // sum of the sequences' mean corrections, metres
  float max_correction = 0;
  int unreached = 0, foot_frames = 0, count = 0;
  void Add(const FootLockReport& r, int frames, int feet) {
    correction += r.mean_correction;
    max_correction = std::max(max_correction, r.max_correction);
    unreached += r.unreached_frames;
    foot_frames += frames * feet;
    ++count;
  }
  double MeanMm() const { return 1000 * correction / std::max(1, count); }
  double UnreachedPercent() const { return 100.0 * unreached / std::max(1, foot_frames); }
  nlohmann::json Json() const {
    return {{"mean_correction_mm", MeanMm()}, {"max_correction_mm", 1000 * max_correction},
            {"unreached_percent", UnreachedPercent()}};
  }
};

absl::Status RunEval(const EvalArgs& args) {
  SMD_ASSIGN_OR_RETURN(c10::Device device, ParseDevice(args.device));
  SMD_ASSIGN_OR_RETURN(ModelBundle bundle, LoadModelBundle(args.model, device));
  SMD_ASSIGN_OR_RETURN(BodyModel body, BuildProceduralBody());
  if (body.id != bundle.body.body_model_id) {
    return absl::FailedPreconditionError(absl::StrCat(
        "smd eval draws targets from the procedural body; this model is for \"",
        bundle.body.body_model_id, "\""));
  }
  SMD_RETURN_IF_ERROR(CheckBundleTopology(bundle, body.TemplateMesh()));
  const std::vector<std::string> actions = args.actions.empty() ? bundle.action_names : args.actions;
  for (const std::string& a : actions) {
    absl::StatusOr<int> id = FindAction(bundle, a);
    if (!id.ok()) return absl::InvalidArgumentError(absl::StrCat("--actions: ", id.status().message()));
  }
  SMD_ASSIGN_OR_RETURN(BodyModelTensors tensors, BodyModelTensors::Create(body, c10::Device(c10::kCPU)));

  GenerateOptions options = DefaultGenerateOptions(bundle);
  options.frames = args.frames;
  SMD_RETURN_IF_ERROR(OverrideSampling(args.sampler, args.steps, args.guidance_dynamic, args.guidance_shape, &options));
  MotionGenerator generator(&bundle);
  ShapeConsistencyMeter meter(&bundle.shape, bundle.basis);
  ShapeConsistencyMeter real_meter(&bundle.shape, bundle.basis);  // real motion, same bodies
  PhysicalSums all, grounded, locked;  // the model's own output, grounded, and feet locked too
  LockSums lock;
  SMD_ASSIGN_OR_RETURN(const LegRig legs, bundle.body.Legs());
  std::map<std::string, PhysicalSums> per_action;
  std::map<std::string, SpeedSums> speeds;
  const int k = bundle.config.k;
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < args.sequences; ++s) {
    const int b = s % args.bodies, p = (s / args.bodies) % args.poses;
    // Seeds far from the dataset's (1, 2, ...) so the bodies are new to the model.
    const Eigen::VectorXf shape = RandomShape(body, 100000u + 1000u * args.seed + b);
    BodyPose pose = p == 0 ? TPose(body.num_joints()) : RandomPose(7000u + 100u * args.seed + p);
    pose.rotations.row(0).setZero();  // upright, facing +Z: targets' facing is taken as is
    SMD_ASSIGN_OR_RETURN(Vertices target, PoseVertices(tensors, shape, pose));
    const std::string& action = actions[s % actions.size()];
    SMD_ASSIGN_OR_RETURN(torch::Tensor z_s, generator.ShapeEmbedding(target));
    SMD_ASSIGN_OR_RETURN(torch::Tensor z_d, generator.ActionEmbedding(action));
    options.seed = static_cast<uint64_t>(args.seed) * 1000003u + s;
    SMD_ASSIGN_OR_RETURN(torch::Tensor x0, generator.Generate(z_d, z_s, options));
    MeshMotion motion = ToMeshMotion(bundle, x0);
    SpeedSums& speed = speeds[action];
    speed.raw += GroundSpeed(motion.root_translation, motion.fps);
    ++speed.count;
    SMD_ASSIGN_OR_RETURN(PhysicalMetrics m,
                         ComputePhysicalMetrics(motion.vertices, motion.num_vertices(),
                                                {bundle.body.left_foot, bundle.body.right_foot}));
    all.Add(m);
    per_action[action].Add(m);
    // The same motion with planted feet put on the ground ...
    SMD_RETURN_IF_ERROR(GroundMeshMotion({}, &motion).status());
    SMD_ASSIGN_OR_RETURN(PhysicalMetrics g,
                         ComputePhysicalMetrics(motion.vertices, motion.num_vertices(),
                                                {bundle.body.left_foot, bundle.body.right_foot}));
    grounded.Add(g);
    // ... and with planted feet held still: exactly what `smd generate` writes.
    SMD_ASSIGN_OR_RETURN(FootLockReport lock_report, LockPlantedFeet({}, legs, &motion));
    lock.Add(lock_report, motion.num_frames(), static_cast<int>(legs.legs.size()));
    ProjectOntoBasis(bundle, &motion);
    SMD_ASSIGN_OR_RETURN(PhysicalMetrics l,
                         ComputePhysicalMetrics(motion.vertices, motion.num_vertices(),
                                                {bundle.body.left_foot, bundle.body.right_foot}));
    locked.Add(l);
    torch::Tensor v = torch::from_blob(target.data(), {target.rows(), 3}, torch::kFloat32).clone();
    torch::Tensor pelvis = bundle.body.joint_regressor[0].to(torch::kCPU).matmul(v);
    meter.Add(x0.slice(1, 0, k), v - pelvis);
    SMD_ASSIGN_OR_RETURN(ReferenceMotion real,
                         ProceduralReferenceMotion(body, tensors, bundle.basis, action, shape,
                                                   args.frames, 50000u + 1000u * args.seed + s));
    real_meter.Add(real.coefficients, v - pelvis);
    speed.real += GroundSpeed(real.root_translation, real.fps);
    if ((s + 1) % 10 == 0 || s + 1 == args.sequences) {
      spdlog::info("evaluated {}/{} sequences", s + 1, args.sequences);
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const ShapeConsistency sc = meter.Result();
  const ShapeConsistency real = real_meter.Result();

  std::printf("model: %s\n", args.model.c_str());
  std::printf("sequences: %d (%d new bodies x %d poses, actions cycled), %s-%d, guidance %.2f/%.2f, "
              "%d frames, %.1f s per sequence\n",
              args.sequences, args.bodies, args.poses, SamplerKindName(options.sampler.kind),
              options.sampler.steps, options.guidance.dynamic, options.guidance.shape, args.frames,
              seconds / args.sequences);
  std::printf("\nshape consistency (mm, mean +- std over vertices and frames):\n");
  std::printf("  within a sequence   %7.2f +- %.2f\n", sc.within_mm.mean, sc.within_mm.std);
  std::printf("  against the target  %7.2f +- %.2f\n", sc.target_mm.mean, sc.target_mm.std);
  std::printf("  basis compression   %7.2f +- %.2f   (k = %d)\n", sc.compression_mm.mean,
              sc.compression_mm.std, k);
  std::printf("  real motion of the same bodies and actions (the shape encoder's floor):\n");
  std::printf("    within a sequence %7.2f +- %.2f\n", real.within_mm.mean, real.within_mm.std);
  std::printf("    against the target%7.2f +- %.2f\n", real.target_mm.mean, real.target_mm.std);
  std::printf("\nphysical metrics (mm, mean over sequences; contact within 5 mm):\n");
  std::printf("  %-20s %9s %11s %9s %9s\n", "action", "penetr.", "max penetr.", "floating", "skating");
  auto row = [](const std::string& name, const PhysicalSums& p) {
    const double n = std::max(1, p.count);
    std::printf("  %-20s %9.1f %11.1f %9.1f %9.2f\n", name.c_str(), p.penetration / n,
                p.max_penetration, p.floating / n, p.skating / n);
  };
  for (const auto& [name, sums] : per_action) row(name, sums);
  row("all", all);
  row("all, grounded", grounded);          // after GroundMeshMotion
  row("all, grounded + locked", locked);   // and LockPlantedFeet: what smd generate writes
  std::printf("  foot locking moved the feet %.1f mm on average, %.1f mm at most; out of the "
              "leg's reach in %.1f %% of foot frames\n",
              lock.MeanMm(), 1000 * lock.max_correction, lock.UnreachedPercent());
  std::printf("\nground speed (m/s, mean over sequences; root path sampled every 0.5 s):\n");
  std::printf("  %-20s %9s %9s\n", "action", "generated", "real");
  for (const auto& [name, v] : speeds) {
    std::printf("  %-20s %9.2f %9.2f\n", name.c_str(), v.Mean(v.raw), v.Mean(v.real));
  }

  if (!args.json.empty()) {
    nlohmann::json j;
    j["model"] = args.model;
    j["sequences"] = args.sequences;
    j["sampler"] = absl::StrCat(SamplerKindName(options.sampler.kind), "-", options.sampler.steps);
    j["frames"] = args.frames;
    j["seconds_per_sequence"] = seconds / args.sequences;
    j["shape_consistency_mm"] = {
        {"within", {sc.within_mm.mean, sc.within_mm.std}},
        {"target", {sc.target_mm.mean, sc.target_mm.std}},
        {"compression", {sc.compression_mm.mean, sc.compression_mm.std}}};
    j["shape_consistency_mm_real_motion"] = {
        {"within", {real.within_mm.mean, real.within_mm.std}},
        {"target", {real.target_mm.mean, real.target_mm.std}}};
    j["physical_mm"] = all.Json();
    j["physical_mm_grounded"] = grounded.Json();
    j["physical_mm_grounded_locked"] = locked.Json();
    j["foot_locking"] = lock.Json();
    for (const auto& [name, sums] : per_action) j["physical_mm_per_action"][name] = sums.Json();
    for (const auto& [name, v] : speeds) j["ground_speed_m_per_s"][name] = v.Json();
    SMD_RETURN_IF_ERROR(WriteFileAtomically(args.json, j.dump(2) + "\n"));
  }
  return absl::OkStatus();
}

}  // namespace

void AddEvalCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* eval = app.add_subcommand("eval", "evaluate a model");
  eval->require_subcommand(1);
  CLI::App* cmd = eval->add_subcommand(
      "shape", "shape consistency (§4.2) and physical metrics of motions for new bodies");
  cmd->add_option("--model", args->model, "model bundle")->capture_default_str();
  cmd->add_option("--sequences", args->sequences, "motions to generate")->capture_default_str();
  cmd->add_option("--bodies", args->bodies, "distinct new bodies")->capture_default_str();
  cmd->add_option("--poses", args->poses, "target poses per body (first: T-pose)")->capture_default_str();
  cmd->add_option("--frames", args->frames, "frames per motion")->capture_default_str();
  cmd->add_option("--sampler", args->sampler, "ddpm|ddim; default: the model's")->check(CLI::IsMember({"ddpm", "ddim"}));
  cmd->add_option("--steps", args->steps, "denoising steps; default: the model's");
  cmd->add_option("--guidance-dynamic", args->guidance_dynamic, "s_d; default: the model's");
  cmd->add_option("--guidance-shape", args->guidance_shape, "s_s; default: the model's");
  cmd->add_option("--seed", args->seed, "seed")->capture_default_str();
  cmd->add_option("--actions", args->actions, "only these actions (comma-separated); default all")
      ->delimiter(',');
  cmd->add_option("--json", args->json, "also write the results as JSON");
  cmd->add_option("--device", args->device, "cpu, cuda or cuda:N")->capture_default_str();
  cmd->callback([args, exit_code] { ReportStatus(RunEval(*args), exit_code); });
  AddEvalMotionCommand(*eval, exit_code);
  AddEvalDenoiseCommand(*eval, exit_code);
}

}  // namespace smd::tools
