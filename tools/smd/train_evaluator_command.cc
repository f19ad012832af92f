// smd train-evaluator: trains the motion evaluator (core/eval/evaluator_trainer.h) on the
// procedural library and, with --bvh-dir, real capture retargeted onto the procedural body,
// and writes it as one .smdeval file. Subjects are split as the dataset splits them
// (core/data/split.h): the evaluator learns from the train split and reports on the test
// split, whose bodies and performers it never saw.
//
//   smd train-evaluator --out models/smd-evaluator.smdeval --subjects 40 \
//       --bvh-dir ../shared/data/cmu-mocap/bvh --bvh-dir ../shared/data/cmu-mocap/bvh-mb \
//       --descriptions ../shared/data/cmu-mocap/descriptions.tsv \
//       --captions ../shared/data/cmu-mocap/captions.tsv \
//       --mapping models/retarget/cmu_daz_to_smpl.json --mapping models/retarget/cmu_asf_to_smpl.json \
//       --mapping models/retarget/cmu_mb_to_smpl.json
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/body/body_forward.h"
#include "core/body/procedural_body.h"
#include "core/data/procedural_source.h"
#include "core/data/progress.h"
#include "core/data/split.h"
#include "core/eval/clip_features.h"
#include "core/eval/evaluator_trainer.h"
#include "core/motion/procedural_motion.h"
#include "core/util/status_macros.h"
#include "spdlog/spdlog.h"
#include "tools/smd/capture_sources.h"
#include "tools/smd/commands.h"

namespace smd::tools {
namespace {

struct TrainEvaluatorArgs {
  std::string out;
  int subjects = 40;
  int clips_per_action = 3;
  uint64_t seed = 1;
  CaptureArgs capture;
  EvaluatorTrainConfig train;
  bool no_progress = false;
};

// The clips of `source` as the evaluator reads them, into the train or test list by their
// subject's split (validation subjects are left out); new action names are appended.
absl::Status Collect(const BodyModel& body, const BodyModelTensors& tensors, const FeatureSkeleton& skeleton,
                     const MotionSource& source, bool progress, std::vector<std::string>* actions,
                     std::vector<EvaluatorClip>* train, std::vector<EvaluatorClip>* test) {
  ProgressBar bar({.total = source.num_clips(), .unit = "clips", .label = source.name(), .enabled = progress});
  int64_t skipped = 0;
  for (int64_t i = 0; i < source.num_clips(); ++i) {
    bar.Add(1);
    SMD_ASSIGN_OR_RETURN(MotionClip clip, source.Clip(i));
    const Split split = AssignSplit(clip.subject, SplitRatios{});
    absl::StatusOr<FeatureRows> features = ClipFeatures(body, tensors, clip, skeleton);
    if (split == Split::kVal || clip.captions.empty() || !features.ok() || features->rows() < kMovementStride) {
      ++skipped;
      continue;
    }
    int action = -1;
    if (!clip.action.empty()) {
      auto it = std::find(actions->begin(), actions->end(), clip.action);
      if (it == actions->end()) it = actions->insert(actions->end(), clip.action);
      action = static_cast<int>(it - actions->begin());
    }
    (split == Split::kTrain ? train : test)->push_back({clip.id, action, clip.captions, *std::move(features)});
  }
  bar.Finish();
  spdlog::info("{}: {} clips, {} left out (validation subjects, no caption, or under {} frames)", source.name(),
               source.num_clips(), skipped, kMovementStride);
  return absl::OkStatus();
}

absl::Status Run(const TrainEvaluatorArgs& args) {
  SMD_ASSIGN_OR_RETURN(BodyModel body, BuildProceduralBody());
  SMD_ASSIGN_OR_RETURN(BodyModelTensors tensors, BodyModelTensors::Create(body, c10::Device(c10::kCPU)));
  SMD_ASSIGN_OR_RETURN(FeatureSkeleton skeleton, BodyFeatureSkeleton(body));

  std::vector<std::unique_ptr<MotionSource>> sources;
  sources.push_back(std::make_unique<ProceduralMotionSource>(
      body, ProceduralSourceOptions{.num_subjects = args.subjects, .clips_per_action = args.clips_per_action,
                                    .seed = args.seed}));
  SMD_ASSIGN_OR_RETURN(std::vector<std::unique_ptr<MotionSource>> capture, OpenCaptureSources(body, args.capture));
  for (auto& source : capture) sources.push_back(std::move(source));
  std::vector<std::string> actions = ActionNames();
  std::vector<EvaluatorClip> train, test;
  for (const auto& source : sources) {
    SMD_RETURN_IF_ERROR(Collect(body, tensors, skeleton, *source, !args.no_progress, &actions, &train, &test));
  }
  std::vector<std::string> captions;
  for (const EvaluatorClip& clip : train) captions.insert(captions.end(), clip.captions.begin(), clip.captions.end());
  TextVocabulary vocabulary = TextVocabulary::Build(captions);
  EvaluatorConfig config;
  config.vocabulary_size = static_cast<int>(vocabulary.size());
  config.num_actions = static_cast<int>(actions.size());
  // The networks' initial weights come from LibTorch's generator: seeded, so that the same
  // command gives the same evaluator.
  torch::manual_seed(args.seed);
  SMD_ASSIGN_OR_RETURN(MotionEvaluator evaluator, NewMotionEvaluator(config, std::move(vocabulary), actions,
                                                                     skeleton, c10::Device(c10::kCPU)));
  spdlog::info("training on {} clips, testing on {}, {} actions, {} words", train.size(), test.size(),
               actions.size(), config.vocabulary_size - 2);
  SMD_ASSIGN_OR_RETURN(EvaluatorTrainReport r,
                       TrainMotionEvaluator(train, test, args.train, &evaluator, !args.no_progress));
  SMD_RETURN_IF_ERROR(SaveMotionEvaluator(evaluator, args.out));
  std::printf("evaluator: %s\n", args.out.c_str());
  std::printf("train clips %zu, test clips %zu (held-out subjects)\n", train.size(), test.size());
  std::printf("autoencoder loss %.4f, contrastive loss %.3f, action loss %.3f\n", r.reconstruction, r.contrastive,
              r.action);
  if (test.size() >= 32) {
    std::printf("test R-precision top-3 %.3f (chance 0.094), action accuracy %.3f\n", r.test_top3,
                r.test_action_accuracy);
  } else {
    // R-precision draws batches of 32 test pairs; fewer clips cannot fill one.
    std::printf("test: %zu clips, too few for R-precision (32); action accuracy %s\n", test.size(),
                test.empty() ? "n/a" : absl::StrFormat("%.3f", r.test_action_accuracy).c_str());
  }
  return absl::OkStatus();
}

}  // namespace

void AddTrainEvaluatorCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<TrainEvaluatorArgs>();
  CLI::App* cmd = app.add_subcommand("train-evaluator", "train the motion evaluator (FID, R-precision, accuracy)");
  cmd->add_option("--out", args->out, "evaluator file to write (.smdeval)")->required();
  cmd->add_option("--subjects", args->subjects, "procedural bodies")->capture_default_str();
  cmd->add_option("--clips-per-action", args->clips_per_action, "procedural clips per body and action")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "procedural library and training seed")->capture_default_str();
  AddCaptureOptions(cmd, &args->capture);
  cmd->add_option("--window", args->train.window, "frames per training window")->capture_default_str();
  cmd->add_option("--batch", args->train.batch, "pairs per batch")->capture_default_str();
  cmd->add_option("--autoencoder-steps", args->train.autoencoder_steps, "movement autoencoder steps")
      ->capture_default_str();
  cmd->add_option("--steps", args->train.steps, "contrastive and classifier steps")->capture_default_str();
  cmd->add_option("--lr", args->train.lr, "Adam learning rate")->capture_default_str();
  cmd->add_flag("--no-progress", args->no_progress, "no progress bars");
  cmd->callback([args, exit_code] {
    args->train.seed = static_cast<uint32_t>(args->seed);
    ReportStatus(Run(*args), exit_code);
  });
}

}  // namespace smd::tools
