// `smd train-shape` and `smd train`: the shape autoencoder, then the denoiser (core/train).
//
//   smd train-shape --dataset out/data-procedural --out out/shape
//   smd train --preset cpu --dataset out/data-procedural
//       --shape-model out/shape/shape.smdshape --out out/train-cpu
//   smd train --config models/smd-default.train.json      # the same, from a file
//
// A run directory with a checkpoint resumes where it stopped.
#include <ATen/Parallel.h>

#include <cstdio>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "core/data/dataset_format.h"
#include "core/train/shape_trainer.h"
#include "core/train/train_config.h"
#include "core/train/trainer.h"
#include "core/util/device.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"
#include "spdlog/spdlog.h"
#include "tools/smd/commands.h"
#include "tools/smd/dataset_body.h"

namespace smd::tools {
namespace {

struct TrainArgs {
  std::string config_file;
  std::string preset = "cpu";
  std::string dataset, shape_model, out, body;
  int64_t steps = 0;
  int64_t stop_after = 0;
  uint64_t seed = 0;
  std::string device = "cpu";
  std::string cache_dir;
  int threads = 0;
  bool no_progress = false;
};

// A config file's text, or {"preset": ...} when there is none; flags override its keys.
absl::StatusOr<std::string> ConfigText(const TrainArgs& args) {
  if (args.config_file.empty()) return absl::StrCat("{\"preset\": \"", args.preset, "\"}");
  return ReadFileToString(args.config_file);
}

void Override(const TrainArgs& args, std::string* dataset, std::string* out, int64_t* steps,
              uint64_t* seed) {
  if (!args.dataset.empty()) *dataset = args.dataset;
  if (!args.out.empty()) *out = args.out;
  if (args.steps > 0) *steps = args.steps;
  if (args.seed > 0) *seed = args.seed;
}

absl::Status RunTrainShape(const TrainArgs& args) {
  SMD_ASSIGN_OR_RETURN(std::string text, ConfigText(args));
  SMD_ASSIGN_OR_RETURN(ShapeTrainConfig config,
                       ParseShapeTrainConfig(text, args.config_file.empty() ? "--preset" : args.config_file));
  Override(args, &config.dataset, &config.out, &config.steps, &config.seed);
  SMD_ASSIGN_OR_RETURN(c10::Device device, ParseDevice(args.device));
  SMD_ASSIGN_OR_RETURN(ShapeTrainReport r, TrainShapeModel(config, device, !args.no_progress));
  std::printf("shape model: %s\n", r.model.c_str());
  std::printf("held-out subjects: T-pose reconstruction %.2f mm; embedding distance %.3f between "
              "two poses of a body, %.3f between bodies\n",
              r.reconstruction_mm, r.same_body_distance, r.other_body_distance);
  return absl::OkStatus();
}

absl::Status RunTrain(const TrainArgs& args) {
  SMD_ASSIGN_OR_RETURN(std::string text, ConfigText(args));
  SMD_ASSIGN_OR_RETURN(TrainConfig config,
                       ParseTrainConfig(text, args.config_file.empty() ? "--preset" : args.config_file));
  Override(args, &config.dataset, &config.out, &config.steps, &config.seed);
  if (!args.shape_model.empty()) config.shape_model = args.shape_model;
  SMD_RETURN_IF_ERROR(ValidateTrainConfig(config));
  SMD_ASSIGN_OR_RETURN(c10::Device device, ParseDevice(args.device));
  SMD_ASSIGN_OR_RETURN(Dataset dataset, OpenDataset(config.dataset));
  SMD_ASSIGN_OR_RETURN(BodyModel body, LoadDatasetBody(dataset.manifest(), args.body));
  SMD_ASSIGN_OR_RETURN(SpectralBasis basis,
                       LoadCachedBasis(body, dataset.manifest().k, args.cache_dir));
  if (basis.topology_hash != dataset.manifest().basis_topology_hash) {
    return absl::FailedPreconditionError("the cached basis is not the dataset's topology");
  }
  SMD_ASSIGN_OR_RETURN(TrainReport r, TrainDenoiser(config, body, basis, device,
                                                    !args.no_progress, args.stop_after));
  if (r.resumed_from > 0) std::printf("resumed from step %lld\n", static_cast<long long>(r.resumed_from));
  std::printf("steps: %lld of %lld; final training loss %.5f, validation loss %.5f\n",
              static_cast<long long>(r.steps), static_cast<long long>(config.steps), r.final_loss,
              r.validation_loss);
  if (!r.bundle.empty()) std::printf("model bundle: %s\n", r.bundle.c_str());
  return absl::OkStatus();
}

void AddCommonFlags(CLI::App* cmd, TrainArgs* args) {
  cmd->add_option("--config", args->config_file, "JSON config (core/train/train_config.h)");
  cmd->add_option("--preset", args->preset, "cpu|paper, when there is no --config")
      ->check(CLI::IsMember({"cpu", "paper"}))
      ->capture_default_str();
  cmd->add_option("--dataset", args->dataset, "dataset directory (overrides the config)");
  cmd->add_option("--out", args->out, "run directory (overrides the config)");
  cmd->add_option("--steps", args->steps, "training steps (overrides the config)");
  cmd->add_option("--seed", args->seed, "seed (overrides the config)");
  cmd->add_option("--device", args->device, "cpu, cuda or cuda:N")->capture_default_str();
  cmd->add_option("--threads", args->threads, "LibTorch intra-op threads (0: LibTorch's default)");
  cmd->add_flag("--no-progress", args->no_progress, "no progress bar");
}

}  // namespace

void AddTrainCommands(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<TrainArgs>();
  args->cache_dir = DefaultCacheDirectory();
  auto report = [exit_code](const absl::Status& status) { ReportStatus(status, exit_code); };
  CLI::App* shape = app.add_subcommand("train-shape", "train the shape autoencoder (paper §3.4)");
  AddCommonFlags(shape, args.get());
  shape->callback([args, report] {
    if (args->threads > 0) at::set_num_threads(args->threads);
    report(RunTrainShape(*args));
  });

  CLI::App* train = app.add_subcommand("train", "train the STAE denoiser and write a model bundle");
  AddCommonFlags(train, args.get());
  train->add_option("--shape-model", args->shape_model, "shape model from smd train-shape");
  train->add_option("--body", args->body, "the dataset's body (.smdbody), if not procedural");
  train->add_option("--cache", args->cache_dir, "basis cache directory")->capture_default_str();
  train->add_option("--stop-after", args->stop_after,
                    "stop (with a checkpoint) after this many steps of this call");
  train->callback([args, report] {
    if (args->threads > 0) at::set_num_threads(args->threads);
    report(RunTrain(*args));
  });
}

}  // namespace smd::tools
