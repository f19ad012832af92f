#include "core/model/model_config.h"

#include "absl/strings/str_cat.h"
#include "core/util/json_fields.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

void BindCodec(JsonFields& f, SpectralCodecConfig* c) {
  f.Int("channels1", &c->channels1).Int("channels2", &c->channels2);
  f.Int("rows1", &c->rows1).Int("rows2", &c->rows2).Int("kernel", &c->kernel);
}

}  // namespace

void BindStaeConfig(JsonFields& f, StaeConfig* c) {
  f.Int("k", &c->k).Int("latent", &c->latent).Int("heads", &c->heads);
  f.Int("layers", &c->layers).Int("feedforward", &c->feedforward).Float("dropout", &c->dropout);
  f.Int("max_frames", &c->max_frames).Int("shape_dim", &c->shape_dim);
  f.Int("num_actions", &c->num_actions).Int("text_width", &c->text_width);
  f.Int("text_layers", &c->text_layers).Int("text_heads", &c->text_heads);
  f.Int("text_max_tokens", &c->text_max_tokens).Int("external_text_dim", &c->external_text_dim);
  f.Bool("root_path", &c->root_path);
  f.Object("codec", [c](JsonFields& n) { BindCodec(n, &c->codec); });
}

void BindShapeAutoencoderConfig(JsonFields& f, ShapeAutoencoderConfig* c) {
  f.Int("k", &c->k).Int("latent", &c->latent);
  f.Object("codec", [c](JsonFields& n) { BindCodec(n, &c->codec); });
}

namespace {

absl::Status Positive(absl::string_view field, int value) {
  if (value >= 1) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(field, ": must be >= 1, got ", value));
}

absl::Status ValidateCodec(const SpectralCodecConfig& c) {
  SMD_RETURN_IF_ERROR(Positive("codec.channels1", c.channels1));
  SMD_RETURN_IF_ERROR(Positive("codec.channels2", c.channels2));
  SMD_RETURN_IF_ERROR(Positive("codec.rows1", c.rows1));
  SMD_RETURN_IF_ERROR(Positive("codec.rows2", c.rows2));
  if (c.kernel < 1 || c.kernel % 2 == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("codec.kernel: must be odd and >= 1 (same-size convolution), got ", c.kernel));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidateStaeConfig(const StaeConfig& c) {
  for (auto [name, value] : {std::pair<const char*, int>{"k", c.k}, {"latent", c.latent},
                             {"heads", c.heads}, {"layers", c.layers},
                             {"feedforward", c.feedforward}, {"max_frames", c.max_frames},
                             {"shape_dim", c.shape_dim}, {"num_actions", c.num_actions},
                             {"text_width", c.text_width}, {"text_layers", c.text_layers},
                             {"text_heads", c.text_heads}, {"text_max_tokens", c.text_max_tokens}}) {
    SMD_RETURN_IF_ERROR(Positive(name, value));
  }
  if (c.latent % c.heads != 0) {
    return absl::InvalidArgumentError(absl::StrCat("latent: ", c.latent,
                                                   " is not divisible by heads = ", c.heads));
  }
  if (c.text_width % c.text_heads != 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "text_width: ", c.text_width, " is not divisible by text_heads = ", c.text_heads));
  }
  if (!(c.dropout >= 0 && c.dropout < 1)) {
    return absl::InvalidArgumentError(absl::StrCat("dropout: must be in [0, 1), got ", c.dropout));
  }
  return ValidateCodec(c.codec);
}

absl::Status ValidateShapeAutoencoderConfig(const ShapeAutoencoderConfig& c) {
  SMD_RETURN_IF_ERROR(Positive("k", c.k));
  SMD_RETURN_IF_ERROR(Positive("latent", c.latent));
  return ValidateCodec(c.codec);
}

std::string StaeConfigToJson(const StaeConfig& config) {
  return BoundToJson(&BindStaeConfig, config);
}

absl::StatusOr<StaeConfig> ParseStaeConfig(absl::string_view json, absl::string_view source,
                                           const StaeConfig& defaults) {
  StaeConfig config = defaults;
  SMD_RETURN_IF_ERROR(ReadBoundJson(&BindStaeConfig, json, source, &config));
  SMD_RETURN_IF_ERROR(ValidateStaeConfig(config));
  return config;
}

std::string ShapeAutoencoderConfigToJson(const ShapeAutoencoderConfig& config) {
  return BoundToJson(&BindShapeAutoencoderConfig, config);
}

absl::StatusOr<ShapeAutoencoderConfig> ParseShapeAutoencoderConfig(
    absl::string_view json, absl::string_view source, const ShapeAutoencoderConfig& defaults) {
  ShapeAutoencoderConfig config = defaults;
  SMD_RETURN_IF_ERROR(ReadBoundJson(&BindShapeAutoencoderConfig, json, source, &config));
  SMD_RETURN_IF_ERROR(ValidateShapeAutoencoderConfig(config));
  return config;
}

}  // namespace smd
