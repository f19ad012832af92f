#include "core/train/trainer.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>

#include <ATen/CPUGeneratorImpl.h>
#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/body/body_model_file.h"
#include "core/data/dataset_format.h"
#include "core/data/progress.h"
#include "core/diffusion/noise_schedule.h"
#include "core/model/root_trajectory.h"
#include "core/model/archive_file.h"
#include "core/model/model_bundle.h"
#include "core/spectral/tensor_transform.h"
#include "core/text/caption_paraphraser.h"
#include "core/text/prompt_mapper.h"
#include "core/text/wordnet.h"
#include "core/train/ema.h"
#include "core/train/losses.h"
#include "core/train/motion_training_set.h"
#include "core/train/run_log.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"
#include "core/util/torch_status.h"
#include "spdlog/spdlog.h"

namespace smd {
namespace {

constexpr char kCheckpointMagic[] = "SMDCKPT1";
constexpr uint32_t kCheckpointVersion = 2;  // 2: root velocity rows

// The networks being trained and their EMA copies.
struct Networks {
  Stae stae{nullptr}, ema_stae{nullptr};
  DynamicEncoder dynamic{nullptr}, ema_dynamic{nullptr};
};

// Everything a step needs that does not change during the run.
struct RunData {
  TrainConfig config;
  MotionTrainingSet train, val;
  Normalizer normalizer;
  torch::Tensor coefficient_weights;
  torch::Tensor foot_basis;  // [n, k] the sole vertices' basis rows, for L_foot
  int num_vertices = 0;
  TextVocabulary vocabulary;
  std::shared_ptr<TorchScriptTextEncoder> external_text;  // optional
  // Per subject: shape embeddings of its T-pose and posed meshes, [P + 1, S] on device.
  std::vector<torch::Tensor> train_shapes, val_shapes;
  NoiseSchedule schedule = *NoiseSchedule::Cosine(1);
  torch::Device device = torch::kCPU;
};

std::vector<torch::Tensor> EmbedSubjects(ShapeModel& shape, const MotionTrainingSet& set,
                                         const torch::Device& device) {
  std::vector<torch::Tensor> out;
  for (const TrainingSubject& s : set.subjects()) {
    torch::Tensor meshes = torch::cat({s.tpose.unsqueeze(0), s.posed}, 0).to(device);
    out.push_back(shape.Embed(meshes));
  }
  return out;
}

// One forward pass and the losses for a batch drawn with `step_seed`. `train` selects
// training behaviour (dropout, condition dropping, word dropout).
LossTerms StepLosses(RunData& run, Stae& stae, DynamicEncoder& dynamic,
                     const MotionTrainingSet& set, const std::vector<torch::Tensor>& shapes,
                     uint64_t step_seed, bool train) {
  const TrainConfig& c = run.config;
  std::mt19937_64 rng(step_seed);
  MotionBatch mb = set.SampleBatch(rng, c.batch, c.min_frames, c.max_frames);
  const int B = c.batch;
  at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(step_seed ^ 0x5DEECE66Dull);

  torch::Tensor x0 = run.normalizer.Normalize(ToRootVelocity(mb.x0.to(run.device)));
  torch::Tensor mask = mb.mask.to(run.device);
  torch::Tensor t = torch::randint(1, c.diffusion_steps + 1, {B}, gen, torch::kInt64);
  torch::Tensor noise = torch::randn(x0.sizes(), gen, torch::kFloat32).to(run.device);
  torch::Tensor x_t = run.schedule.QSample(x0, t.to(run.device), noise);

  // Dynamic condition: text or action per sample; conditions dropped independently.
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<int64_t> action(B), use_text(B);
  std::vector<uint8_t> keep_d(B), keep_s(B);
  std::vector<torch::Tensor> shape_rows;
  int max_tokens = 1;
  std::vector<std::vector<int64_t>> tokens(B);
  for (int b = 0; b < B; ++b) {
    const int64_t a = mb.action[b].item<int64_t>();
    use_text[b] = !mb.caption[b].empty() && (a < 0 || u(rng) < c.text_fraction);
    action[b] = std::max<int64_t>(a, 0);
    tokens[b] = run.vocabulary.Encode(use_text[b] ? mb.caption[b] : "", c.model.text_max_tokens);
    if (train) {
      for (int64_t& id : tokens[b]) {
        if (u(rng) < c.word_dropout) id = TextVocabulary::kUnknown;
      }
    }
    max_tokens = std::max<int>(max_tokens, static_cast<int>(tokens[b].size()));
    keep_d[b] = !train || u(rng) >= c.drop_dynamic;
    // A sample with neither a caption nor an action trains the unconditional branch, not
    // the first action (whose embedding action[b] = 0 would otherwise be).
    if (a < 0 && mb.caption[b].empty()) keep_d[b] = false;
    keep_s[b] = !train || u(rng) >= c.drop_shape;
    const torch::Tensor& table = shapes[mb.subject[b]];
    shape_rows.push_back(
        table[std::uniform_int_distribution<int64_t>(0, table.size(0) - 1)(rng)]);
  }
  torch::Tensor token_tensor = torch::zeros({B, max_tokens}, torch::kInt64);
  for (int b = 0; b < B; ++b) {
    for (size_t i = 0; i < tokens[b].size(); ++i) token_tensor[b][i] = tokens[b][i];
  }
  auto to_bool = [&](const std::vector<uint8_t>& v) {
    return torch::tensor(std::vector<int64_t>(v.begin(), v.end())).to(torch::kBool).to(run.device);
  };
  torch::Tensor text_rows = torch::tensor(use_text).to(torch::kBool).to(run.device);
  torch::Tensor z_text;
  if (run.external_text != nullptr) {
    absl::StatusOr<torch::Tensor> features = run.external_text->Encode(mb.caption);
    TORCH_CHECK(features.ok(), std::string(features.status().message()));
    z_text = dynamic->ProjectExternal(*features);
  } else {
    z_text = dynamic->EncodeTokens(token_tensor.to(run.device));
  }
  torch::Tensor z_action = dynamic->EncodeActions(torch::tensor(action).to(run.device));

  StaeInput in;
  in.x_t = x_t;
  in.t = t.to(run.device);
  in.frame_mask = mask;
  in.dynamic = torch::where(text_rows.unsqueeze(1), z_text, z_action);
  in.keep_dynamic = to_bool(keep_d);
  in.shape = torch::stack(shape_rows);
  in.keep_shape = to_bool(keep_s);
  torch::Tensor pred = stae->forward(in);
  return ComputeLosses(pred, x0, mask, run.normalizer, run.coefficient_weights, run.num_vertices,
                       c.weights, run.foot_basis);
}

nlohmann::json LossJson(const LossTerms& l) {
  return {{"loss", l.total.item<double>()},       {"diffusion", l.diffusion.item<double>()},
          {"coefficient", l.coefficient.item<double>()}, {"mesh", l.mesh.item<double>()},
          {"position", l.position.item<double>()}, {"residual", l.residual.item<double>()},
          {"foot", l.foot.item<double>()}, {"ground", l.ground.item<double>()}};
}

double Validate(RunData& run, Networks& nets) {
  torch::NoGradGuard no_grad;
  nets.ema_stae->eval();
  nets.ema_dynamic->eval();
  double total = 0;
  for (int i = 0; i < run.config.validation_batches; ++i) {
    total += StepLosses(run, nets.ema_stae, nets.ema_dynamic, run.val, run.val_shapes,
                        StepSeed(run.config.seed ^ 0xA5A5A5A5ull, i), /*train=*/false)
                 .total.item<double>();
  }
  return total / std::max(1, run.config.validation_batches);
}

double LearningRate(const TrainConfig& c, int64_t step) {
  if (step < c.warmup_steps) return c.lr * (step + 1) / static_cast<double>(c.warmup_steps);
  const double progress =
      static_cast<double>(step - c.warmup_steps) / std::max<int64_t>(1, c.steps - c.warmup_steps);
  return c.lr * (0.1 + 0.9 * 0.5 * (1 + std::cos(M_PI * std::min(1.0, progress))));
}

absl::Status SaveCheckpoint(const std::string& path, Networks& nets, torch::optim::Optimizer& opt,
                            int64_t step, const std::string& config_json) {
  torch::serialize::OutputArchive archive;
  WriteString(archive, "config", config_json);
  archive.write("step", torch::tensor(step));
  WriteModule(archive, "stae", nets.stae);
  WriteModule(archive, "dynamic", nets.dynamic);
  WriteModule(archive, "ema_stae", nets.ema_stae);
  WriteModule(archive, "ema_dynamic", nets.ema_dynamic);
  torch::serialize::OutputArchive optimizer;
  opt.save(optimizer);
  archive.write("optimizer", optimizer);
  return WriteArchiveFile(path, kCheckpointMagic, kCheckpointVersion, archive);
}

absl::StatusOr<int64_t> LoadCheckpoint(const std::string& path, Networks& nets,
                                       torch::optim::Optimizer& opt, const std::string& config_json,
                                       const torch::Device& device) {
  SMD_ASSIGN_OR_RETURN(auto archive,
                       ReadArchiveFile(path, kCheckpointMagic, kCheckpointVersion, device));
  SMD_ASSIGN_OR_RETURN(std::string stored, ReadString(*archive, "config"));
  // Where the run lives is not part of what it computes: a moved run directory resumes.
  auto without_out = [](const std::string& json) {
    nlohmann::json j = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
    if (j.is_object()) j.erase("out");
    return j;
  };
  if (without_out(stored) != without_out(config_json)) {
    return absl::FailedPreconditionError(absl::StrCat(
        path, ": the checkpoint was made with another config; resume with the same config or "
              "use a new out directory"));
  }
  SMD_RETURN_IF_ERROR(ReadModule(*archive, "stae", nets.stae, path));
  SMD_RETURN_IF_ERROR(ReadModule(*archive, "dynamic", nets.dynamic, path));
  SMD_RETURN_IF_ERROR(ReadModule(*archive, "ema_stae", nets.ema_stae, path));
  SMD_RETURN_IF_ERROR(ReadModule(*archive, "ema_dynamic", nets.ema_dynamic, path));
  int64_t step = 0;
  SMD_RETURN_IF_ERROR(TorchCall(absl::StrCat("loading ", path), [&] {
    torch::Tensor s;
    archive->read("step", s);
    step = s.item<int64_t>();
    torch::serialize::InputArchive optimizer;
    archive->read("optimizer", optimizer);
    opt.load(optimizer);
  }));
  return step;
}

// FAILED_PRECONDITION naming the first weight of `loaded` whose shape differs from the one
// in `target` (LibTorch's load takes the stored shapes as they are).
absl::Status CheckSameShapes(const torch::nn::Module& loaded, const torch::nn::Module& target,
                             const std::string& source, const std::string& key) {
  auto target_params = target.named_parameters();
  for (const auto& p : loaded.named_parameters()) {
    const torch::Tensor* t = target_params.find(p.key());
    if (t == nullptr || t->sizes() != p.value().sizes()) {
      return absl::FailedPreconditionError(absl::StrCat(
          source, ": the \"", key, "\" weight ", p.key(), " has shape ",
          c10::str(p.value().sizes()), ", this run's ", t ? c10::str(t->sizes()) : "none",
          " (another model config or vocabulary)"));
    }
  }
  return absl::OkStatus();
}

// Only the networks of another run's checkpoint (TrainConfig::init): its step, optimizer
// state and config are not this run's. Refused unless every weight fits this run's networks.
absl::Status LoadNetworks(const std::string& path, const TrainConfig& c, int64_t vocabulary,
                          Networks& nets, const torch::Device& device) {
  SMD_ASSIGN_OR_RETURN(auto archive,
                       ReadArchiveFile(path, kCheckpointMagic, kCheckpointVersion, device));
  // Read into a fresh module of this run's config, check, then copy: `target` keeps the
  // tensors the optimiser holds.
  auto load = [&](const char* key, auto& target, auto loaded) -> absl::Status {
    loaded->to(device);
    SMD_RETURN_IF_ERROR(ReadModule(*archive, key, loaded, path));
    SMD_RETURN_IF_ERROR(CheckSameShapes(*loaded, *target, path, key));
    CopyWeights(*target, *loaded);
    return absl::OkStatus();
  };
  SMD_RETURN_IF_ERROR(load("stae", nets.stae, Stae(c.model)));
  SMD_RETURN_IF_ERROR(load("ema_stae", nets.ema_stae, Stae(c.model)));
  SMD_RETURN_IF_ERROR(load("dynamic", nets.dynamic, DynamicEncoder(c.model, vocabulary)));
  return load("ema_dynamic", nets.ema_dynamic, DynamicEncoder(c.model, vocabulary));
}

// The config with what the data decides filled in, as the run records it.
absl::StatusOr<TrainConfig> Resolve(TrainConfig c, const Dataset& dataset, const ShapeModel& shape) {
  c.model.num_actions = std::max<int>(1, static_cast<int>(dataset.manifest().action_names.size()));
  c.model.shape_dim = shape.config.latent;
  if (shape.config.k != c.model.k) {
    return absl::FailedPreconditionError(absl::StrCat(
        c.shape_model, ": the shape model uses k = ", shape.config.k, ", the config k = ", c.model.k));
  }
  if (shape.topology_hash != dataset.manifest().basis_topology_hash) {
    return absl::FailedPreconditionError(
        absl::StrCat(c.shape_model, ": the shape model was trained on another body topology"));
  }
  SMD_RETURN_IF_ERROR(ValidateTrainConfig(c));
  return c;
}

// `per_caption` WordNet paraphrases of every caption of the training set, the same on
// every run with the same seed (a resumed run rebuilds the same vocabulary).
absl::Status AddParaphrases(int per_caption, uint64_t seed, MotionTrainingSet* set) {
  absl::StatusOr<const WordNet*> wordnet = WordNet::Open();
  if (!wordnet.ok()) {
    return absl::FailedPreconditionError(
        absl::StrCat("paraphrases: ", per_caption, " per caption needs WordNet: ", wordnet.status().message()));
  }
  const CaptionParaphraser paraphraser(*wordnet);
  size_t added = 0, captions = 0;
  for (size_t i = 0; i < set->samples().size(); ++i) {
    std::vector<std::string> more;
    for (const std::string& caption : set->samples()[i].captions) {
      for (std::string& p : paraphraser.Paraphrase(caption, seed, per_caption)) more.push_back(std::move(p));
      ++captions;
    }
    added += more.size();
    set->AddCaptions(i, more);
  }
  spdlog::info("paraphrases: {} added to {} captions through WordNet", added, captions);
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<TrainReport> TrainDenoiser(const TrainConfig& input_config, const BodyModel& body,
                                          const SpectralBasis& basis, const c10::Device& device,
                                          bool show_progress, int64_t stop_after) {
  SMD_RETURN_IF_ERROR(ValidateTrainConfig(input_config));
  SMD_ASSIGN_OR_RETURN(Dataset dataset, OpenDataset(input_config.dataset));
  const DatasetManifest& m = dataset.manifest();
  if (basis.topology_hash != m.basis_topology_hash || body.num_vertices() != m.num_vertices) {
    return absl::FailedPreconditionError(absl::StrCat(
        input_config.dataset, ": the dataset was built on another body or basis topology"));
  }
  if (basis.k() < input_config.model.k) {
    return absl::InvalidArgumentError(
        absl::StrCat("model.k = ", input_config.model.k, " exceeds the basis k = ", basis.k()));
  }
  SMD_ASSIGN_OR_RETURN(ShapeModel shape, LoadShapeModel(input_config.shape_model, device));
  std::shared_ptr<TorchScriptTextEncoder> external_text;
  TrainConfig resolved_input = input_config;
  if (!input_config.external_text_encoder.empty()) {
    SMD_ASSIGN_OR_RETURN(TorchScriptTextEncoder enc,
                         TorchScriptTextEncoder::Load(input_config.external_text_encoder, device));
    resolved_input.model.external_text_dim = enc.dim();
    external_text = std::make_shared<TorchScriptTextEncoder>(std::move(enc));
  }
  SMD_ASSIGN_OR_RETURN(TrainConfig c, Resolve(resolved_input, dataset, shape));
  const std::string config_json = TrainConfigToJson(c);
  std::filesystem::create_directories(c.out);

  RunData run;
  run.config = c;
  run.device = device;
  SMD_ASSIGN_OR_RETURN(NormalizationStats stats, dataset.ReadStats());
  spdlog::info("loading {} (train and val splits)", c.dataset);
  SMD_ASSIGN_OR_RETURN(run.train, MotionTrainingSet::Load(dataset, "train", c.model.k));
  SMD_ASSIGN_OR_RETURN(run.normalizer, Normalizer::FromStats(stats, c.model.k));
  auto [velocity_mean, velocity_std] = run.train.RootVelocityStats();
  run.normalizer = run.normalizer.WithRow(c.model.k + 1, velocity_mean, velocity_std).To(device);
  run.coefficient_weights = CoefficientWeights(run.normalizer);
  run.num_vertices = body.num_vertices();
  if (c.weights.foot > 0 || c.weights.ground > 0) {
    const BundleBody feet = BundleBody::FromBodyModel(body);
    std::vector<int> soles = feet.left_foot;
    soles.insert(soles.end(), feet.right_foot.begin(), feet.right_foot.end());
    SMD_ASSIGN_OR_RETURN(torch::Tensor u, BasisTensor(basis, device, c.model.k));
    run.foot_basis = FootBasis(u, soles);
  }
  SMD_ASSIGN_OR_RETURN(run.schedule, NoiseSchedule::Cosine(c.diffusion_steps, c.noise_shift));
  absl::StatusOr<MotionTrainingSet> val = MotionTrainingSet::Load(dataset, "val", c.model.k);
  if (val.ok()) {
    run.val = *std::move(val);
  } else if (val.status().code() == absl::StatusCode::kFailedPrecondition) {
    spdlog::warn("{}: no validation split; validation is skipped", c.dataset);
  } else {
    return val.status();
  }
  if (c.paraphrases > 0) SMD_RETURN_IF_ERROR(AddParaphrases(c.paraphrases, c.seed, &run.train));
  run.vocabulary = TextVocabulary::Build(run.train.AllCaptions());
  run.external_text = external_text;
  run.train_shapes = EmbedSubjects(shape, run.train, device);
  run.val_shapes = EmbedSubjects(shape, run.val, device);
  const bool validate = !run.val.samples().empty();
  spdlog::info("{} train and {} val windows, {} and {} subjects, vocabulary {} words",
               run.train.samples().size(), run.val.samples().size(),
               run.train.subjects().size(), run.val.subjects().size(), run.vocabulary.size());

  torch::manual_seed(c.seed);  // initial weights
  Networks nets;
  nets.stae = Stae(c.model);
  nets.dynamic = DynamicEncoder(c.model, run.vocabulary.size());
  nets.ema_stae = Stae(c.model);
  nets.ema_dynamic = DynamicEncoder(c.model, run.vocabulary.size());
  for (torch::nn::Module* mod : {static_cast<torch::nn::Module*>(nets.stae.get()),
                                 static_cast<torch::nn::Module*>(nets.dynamic.get()),
                                 static_cast<torch::nn::Module*>(nets.ema_stae.get()),
                                 static_cast<torch::nn::Module*>(nets.ema_dynamic.get())}) {
    mod->to(device);
  }
  CopyWeights(*nets.ema_stae, *nets.stae);
  CopyWeights(*nets.ema_dynamic, *nets.dynamic);
  int64_t parameters = 0;
  std::vector<torch::Tensor> params = nets.stae->parameters();
  for (const torch::Tensor& p : nets.dynamic->parameters()) params.push_back(p);
  for (const torch::Tensor& p : params) parameters += p.numel();
  spdlog::info("STAE + condition encoders: {:.2f} M parameters", parameters / 1e6);

  std::unique_ptr<torch::optim::Optimizer> opt;
  if (c.optimizer == "adamw") {
    opt = std::make_unique<torch::optim::AdamW>(
        params, torch::optim::AdamWOptions(c.lr).weight_decay(c.weight_decay));
  } else {
    opt = std::make_unique<torch::optim::Adam>(params, torch::optim::AdamOptions(c.lr));
  }

  const std::string checkpoint = c.out + "/" + kCheckpointFileName;
  TrainReport report;
  int64_t step = 0;
  if (std::filesystem::exists(checkpoint)) {
    SMD_ASSIGN_OR_RETURN(step, LoadCheckpoint(checkpoint, nets, *opt, config_json, device));
    report.resumed_from = step;
    spdlog::info("resuming {} at step {}", checkpoint, step);
  } else if (!c.init.empty()) {
    SMD_RETURN_IF_ERROR(LoadNetworks(c.init, c, run.vocabulary.size(), nets, device));
    spdlog::info("starting from the networks of {}", c.init);
  }
  // Only now: a refused resume must not overwrite the record of the run it refused.
  SMD_RETURN_IF_ERROR(WriteFileAtomically(c.out + "/config.json", config_json + "\n"));
  SMD_ASSIGN_OR_RETURN(MetricsLog log, MetricsLog::Open(c.out + "/" + kMetricsFileName, step));
  report.final_loss = log.KeptValue("mean_loss");  // replaced by the steps still to run
  report.validation_loss = log.KeptValue("val_loss");

  ProgressBar bar({.total = c.steps, .unit = "steps", .label = "train", .enabled = show_progress,
                   .start = step});
  double interval_loss = 0;
  int interval_count = 0;
  auto interval_start = std::chrono::steady_clock::now();
  const int64_t end = stop_after > 0 ? std::min(c.steps, step + stop_after) : c.steps;
  absl::Status status = TorchCall("training", [&] {
    for (; step < end; ++step) {
      const uint64_t seed = StepSeed(c.seed, step);
      torch::manual_seed(seed);  // dropout
      nets.stae->train();
      nets.dynamic->train();
      const double lr = LearningRate(c, step);
      for (auto& group : opt->param_groups()) group.options().set_lr(lr);
      LossTerms l = StepLosses(run, nets.stae, nets.dynamic, run.train, run.train_shapes, seed, true);
      opt->zero_grad();
      l.total.backward();
      if (c.grad_clip > 0) torch::nn::utils::clip_grad_norm_(params, c.grad_clip);
      opt->step();
      UpdateEma(*nets.ema_stae, *nets.stae, c.ema_decay);
      UpdateEma(*nets.ema_dynamic, *nets.dynamic, c.ema_decay);

      interval_loss += l.total.item<double>();
      ++interval_count;
      bar.Add(1);
      const int64_t done = step + 1;
      if (done % c.log_every == 0 || done == end) {
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                             interval_start).count();
        nlohmann::json j = LossJson(l);
        j["step"] = done;
        j["lr"] = lr;
        j["mean_loss"] = interval_loss / interval_count;
        j["it_per_s"] = interval_count / std::max(seconds, 1e-9);
        log.Write(j.dump());
        bar.SetDetail(absl::StrFormat(
            "loss %.4f (diff %.4f mesh %.2e pos %.2e res %.2e foot %.2e ground %.2e)",
            interval_loss / interval_count, l.diffusion.item<double>(), l.mesh.item<double>(),
            l.position.item<double>(), l.residual.item<double>(), l.foot.item<double>(),
            l.ground.item<double>()));
        report.final_loss = interval_loss / interval_count;
        interval_loss = 0;
        interval_count = 0;
        interval_start = std::chrono::steady_clock::now();
      }
      if (validate && (done % c.validate_every == 0 || done == c.steps)) {
        report.validation_loss = Validate(run, nets);
        log.Write(nlohmann::json({{"step", done}, {"val_loss", report.validation_loss}}).dump());
      }
      if (done % c.checkpoint_every == 0 || done == end) {
        absl::Status s = SaveCheckpoint(checkpoint, nets, *opt, done, config_json);
        if (!s.ok()) throw std::runtime_error(std::string(s.message()));
      }
    }
  });
  SMD_RETURN_IF_ERROR(status);
  bar.Finish();
  report.steps = step;
  if (step < c.steps) return report;  // stopped early (stop_after): no bundle yet

  ModelBundle bundle;
  bundle.config = c.model;
  bundle.diffusion_steps = c.diffusion_steps;
  bundle.noise_shift = c.noise_shift;
  bundle.fps = m.fps;
  bundle.action_names = m.action_names;
  if (bundle.action_names.empty()) bundle.action_names = {"none"};
  bundle.vocabulary = run.vocabulary;
  bundle.external_text = external_text;
  if (external_text == nullptr) {
    // Indexed once here and stored, so that loading the bundle does not repeat it.
    if (absl::StatusOr<const WordNet*> wordnet = WordNet::Open(); wordnet.ok()) {
      bundle.prompt_mapper = std::make_shared<const PromptMapper>(bundle.vocabulary, *wordnet);
    }
  }
  bundle.stae = nets.ema_stae;
  bundle.dynamic = nets.ema_dynamic;
  bundle.normalizer = run.normalizer;
  bundle.shape = shape;
  bundle.body = BundleBody::FromBodyModel(body);
  bundle.body.body_model_hash = BodyModelHash(body);
  SMD_ASSIGN_OR_RETURN(bundle.basis, BasisTensor(basis, torch::kCPU, c.model.k));
  nlohmann::json training = {{"preset", c.preset},
                             {"dataset", c.dataset},
                             {"dataset_body_model_id", m.body_model_id},
                             {"steps", step},
                             {"final_loss", report.final_loss},
                             {"validation_loss", report.validation_loss},
                             {"config", nlohmann::json::parse(config_json)}};
  bundle.training = training.dump();
  report.bundle = c.out + "/" + kBundleFileName;
  SMD_RETURN_IF_ERROR(SaveModelBundle(bundle, report.bundle));
  spdlog::info("wrote {}", report.bundle);
  return report;
}

}  // namespace smd
