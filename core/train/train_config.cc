#include "core/train/train_config.h"

#include "absl/strings/str_cat.h"
#include "core/diffusion/noise_schedule.h"
#include "core/util/json_fields.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

void BindWeights(JsonFields& f, LossWeights* w) {
  f.Float("diffusion", &w->diffusion).Float("coefficient", &w->coefficient);
  f.Float("mesh", &w->mesh).Float("position", &w->position).Float("residual", &w->residual);
  f.Float("root_rows", &w->root_rows).Float("foot", &w->foot).Float("ground", &w->ground);
}

void BindTrain(JsonFields& f, TrainConfig* c) {
  f.String("preset", &c->preset).String("dataset", &c->dataset);
  f.String("shape_model", &c->shape_model).String("out", &c->out);
  f.String("external_text_encoder", &c->external_text_encoder);
  f.Object("model", [c](JsonFields& n) { BindStaeConfig(n, &c->model); });
  f.Int("diffusion_steps", &c->diffusion_steps).Double("noise_shift", &c->noise_shift);
  f.Int("batch", &c->batch).Int64("steps", &c->steps);
  f.String("optimizer", &c->optimizer).Float("lr", &c->lr).Float("weight_decay", &c->weight_decay);
  f.Int64("warmup_steps", &c->warmup_steps).Float("grad_clip", &c->grad_clip);
  f.Float("ema_decay", &c->ema_decay).Int64("checkpoint_every", &c->checkpoint_every);
  f.Int64("validate_every", &c->validate_every).Int("validation_batches", &c->validation_batches);
  f.Int("log_every", &c->log_every);
  f.Uint64("seed", &c->seed);
  f.Float("drop_dynamic", &c->drop_dynamic).Float("drop_shape", &c->drop_shape);
  f.Float("text_fraction", &c->text_fraction).Float("word_dropout", &c->word_dropout);
  f.Int("paraphrases", &c->paraphrases);
  f.String("init", &c->init);
  f.Int("min_frames", &c->min_frames).Int("max_frames", &c->max_frames);
  f.Object("weights", [c](JsonFields& n) { BindWeights(n, &c->weights); });
}

void BindShapeTrain(JsonFields& f, ShapeTrainConfig* c) {
  f.String("preset", &c->preset).String("dataset", &c->dataset).String("out", &c->out);
  f.Object("model", [c](JsonFields& n) { BindShapeAutoencoderConfig(n, &c->model); });
  f.Int("bodies_per_batch", &c->bodies_per_batch).Int64("steps", &c->steps);
  f.Float("lr", &c->lr).Float("temperature", &c->temperature);
  f.Float("contrast_weight", &c->contrast_weight).Float("mesh_weight", &c->mesh_weight).Int("log_every", &c->log_every);
  f.Uint64("seed", &c->seed);
}

absl::StatusOr<std::string> PresetName(const nlohmann::json& j, absl::string_view source) {
  if (!j.is_object()) return absl::InvalidArgumentError(absl::StrCat(source, ": expected a JSON object"));
  if (!j.contains("preset")) return std::string("cpu");
  if (!j["preset"].is_string()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": preset: expected a string"));
  }
  return j["preset"].get<std::string>();
}

}  // namespace

absl::StatusOr<TrainConfig> TrainPreset(absl::string_view name) {
  TrainConfig c;
  // Every new model gets the root rows' own path (StaeConfig::root_path says why).
  c.model.root_path = true;
  if (name == "cpu") {
    // Half the authors' codec channels: the per-frame convolutions over 258 rows cost more
    // than the transformer on a CPU, and halving them doubled the step rate (~0.5 -> ~1
    // step/s on 2 cores) for a model that still fits the data.
    c.model.codec = {16, 32, 64, 32, 3};
    // Table 1's weights were set for the authors' data: 3 s windows whose root translation
    // spans about a metre. Here a 6 s run spans up to 20 m, so lambda_p = 50 on the raw
    // translation error made L_pos ~100x the other terms, and with gradient clipping the
    // coefficients stopped learning (measured: L_diff flat at ~1.1 over 500 steps). The
    // root rows are already in L_diff in normalised units, so L_pos and L_res are kept as
    // small regularisers, and L_mesh (m^2 per vertex, ~1e-2 at the start) is scaled up.
    c.weights.position = 1;
    c.weights.residual = 100;
    c.weights.mesh = 100;
    // The two root rows count as 32 of the 258 rows of L_diff (see LossWeights).
    c.weights.root_rows = 16;
    // L_foot (not in the paper) stays off in the preset; the default model's config
    // (models/smd-default.train.json) sets 100, L_res's weight, whose scale it shares.
    // 500 was worse on every measure (docs/MODEL.md).
    return c;
  }
  if (name == "paper") {
    c.preset = "paper";
    c.model.k = 1024;
    c.model.latent = 256;
    c.model.heads = 8;
    c.model.layers = 8;
    c.model.feedforward = 1024;
    c.model.dropout = 0.2f;
    c.model.max_frames = 196;
    c.optimizer = "adam";
    c.lr = 1e-4f;
    c.weight_decay = 0;
    c.batch = 32;
    c.steps = 200000;
    c.checkpoint_every = 5000;
    c.validate_every = 5000;
    c.ema_decay = 0.9999f;
    c.max_frames = 196;
    return c;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("preset: expected \"cpu\" or \"paper\", got \"", name, "\""));
}

absl::StatusOr<ShapeTrainConfig> ShapeTrainPreset(absl::string_view name) {
  ShapeTrainConfig c;
  if (name == "cpu") return c;
  if (name == "paper") {
    c.preset = "paper";
    c.model.k = 1024;
    c.model.latent = 128;
    c.steps = 20000;
    c.lr = 1e-4f;
    return c;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("preset: expected \"cpu\" or \"paper\", got \"", name, "\""));
}

absl::Status ValidateTrainConfig(const TrainConfig& c) {
  SMD_RETURN_IF_ERROR(ValidateStaeConfig(c.model));
  auto fail = [](absl::string_view field, absl::string_view why) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": ", why));
  };
  if (c.dataset.empty()) return fail("dataset", "is required");
  if (c.shape_model.empty()) return fail("shape_model", "is required (smd train-shape makes one)");
  if (c.out.empty()) return fail("out", "is required");
  if (c.optimizer != "adam" && c.optimizer != "adamw") return fail("optimizer", "must be adam or adamw");
  if (c.batch < 1 || c.steps < 1 || c.diffusion_steps < 1) {
    return fail("batch/steps/diffusion_steps", "must be >= 1");
  }
  // NoiseSchedule's own bounds, read from its header: calling Cosine here would link the
  // torch-free config parser (and its fuzzer) against LibTorch.
  if (!(c.noise_shift >= NoiseSchedule::kMinShift && c.noise_shift <= NoiseSchedule::kMaxShift)) {
    return fail("noise_shift", absl::StrCat("must be in [", NoiseSchedule::kMinShift, ", ", NoiseSchedule::kMaxShift, "]"));
  }
  if (c.min_frames < 2 || c.max_frames < c.min_frames || c.max_frames > c.model.max_frames) {
    return fail("min_frames/max_frames",
                absl::StrCat("need 2 <= min_frames <= max_frames <= model.max_frames (",
                             c.model.max_frames, ")"));
  }
  if (c.paraphrases < 0 || c.paraphrases > 8) return fail("paraphrases", "must be in [0, 8]");
  for (float p : {c.drop_dynamic, c.drop_shape, c.text_fraction, c.word_dropout}) {
    if (!(p >= 0 && p <= 1)) return fail("drop_*/text_fraction/word_dropout", "must be in [0, 1]");
  }
  if (c.checkpoint_every < 1 || c.validate_every < 1 || c.log_every < 1) {
    return fail("checkpoint_every/validate_every/log_every", "must be >= 1");
  }
  return absl::OkStatus();
}

absl::Status ValidateShapeTrainConfig(const ShapeTrainConfig& c) {
  SMD_RETURN_IF_ERROR(ValidateShapeAutoencoderConfig(c.model));
  if (c.dataset.empty()) return absl::InvalidArgumentError("dataset: is required");
  if (c.out.empty()) return absl::InvalidArgumentError("out: is required");
  if (c.bodies_per_batch < 2) return absl::InvalidArgumentError("bodies_per_batch: must be >= 2");
  if (c.steps < 1 || c.log_every < 1) return absl::InvalidArgumentError("steps/log_every: must be >= 1");
  if (!(c.temperature > 0)) return absl::InvalidArgumentError("temperature: must be > 0");
  return absl::OkStatus();
}

absl::StatusOr<TrainConfig> ParseTrainConfig(absl::string_view json, absl::string_view source) {
  SMD_ASSIGN_OR_RETURN(nlohmann::json j, ParseJsonText(json, source));
  SMD_ASSIGN_OR_RETURN(std::string preset, PresetName(j, source));
  SMD_ASSIGN_OR_RETURN(TrainConfig c, TrainPreset(preset));
  SMD_RETURN_IF_ERROR(ReadBoundJson(&BindTrain, json, source, &c));
  absl::Status valid = ValidateStaeConfig(c.model);
  if (!valid.ok()) return absl::InvalidArgumentError(absl::StrCat(source, ": model.", valid.message()));
  return c;
}

absl::StatusOr<ShapeTrainConfig> ParseShapeTrainConfig(absl::string_view json,
                                                       absl::string_view source) {
  SMD_ASSIGN_OR_RETURN(nlohmann::json j, ParseJsonText(json, source));
  SMD_ASSIGN_OR_RETURN(std::string preset, PresetName(j, source));
  SMD_ASSIGN_OR_RETURN(ShapeTrainConfig c, ShapeTrainPreset(preset));
  SMD_RETURN_IF_ERROR(ReadBoundJson(&BindShapeTrain, json, source, &c));
  absl::Status valid = ValidateShapeAutoencoderConfig(c.model);
  if (!valid.ok()) return absl::InvalidArgumentError(absl::StrCat(source, ": ", valid.message()));
  return c;
}

std::string TrainConfigToJson(const TrainConfig& config) {
  return BoundToJson(&BindTrain, config);
}

std::string ShapeTrainConfigToJson(const ShapeTrainConfig& config) {
  return BoundToJson(&BindShapeTrain, config);
}

}  // namespace smd
