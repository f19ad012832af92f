// The sizes of the SMD networks: the STAE denoiser (paper §3.3, Figure 4), its condition
// encoders, and the shape autoencoder (§3.4). Everything the paper fixes is configurable;
// the defaults are the `cpu` preset's (see core/train/train_config.h for the presets).
#ifndef SMD_CORE_MODEL_MODEL_CONFIG_H_
#define SMD_CORE_MODEL_MODEL_CONFIG_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace smd {

// The per-frame spectral encoder / decoder (METHOD-NOTES "Denoiser"): over the rows of a
// frame treated as 3 channels, Conv1d(3 -> c1) -> Linear(rows -> r1) -> ELU ->
// Conv1d(c1 -> c2) -> Linear(r1 -> r2) -> ELU -> flatten -> Linear(c2 * r2 -> latent).
struct SpectralCodecConfig {
  int channels1 = 32, channels2 = 64;
  int rows1 = 64, rows2 = 32;
  int kernel = 3;
};

struct StaeConfig {
  int k = 256;              // spectral coefficients per frame; input rows are k + 2
  int latent = 256;         // transformer width d
  int heads = 4;
  int layers = 4;
  int feedforward = 512;
  float dropout = 0.1f;
  int max_frames = 120;     // positional-encoding length (frames; +1 for the z_td token)
  SpectralCodecConfig codec;
  int shape_dim = 128;      // the shape embedding z_s (shape autoencoder's latent)
  int num_actions = 10;
  int text_width = 128;     // the trained text encoder
  int text_layers = 2;
  int text_heads = 4;
  int text_max_tokens = 32;
  // > 0: text is embedded by an external TorchScript encoder of this output width
  // (torchscript_text_encoder.h) followed by a trained projection, instead of the
  // trained text encoder.
  int external_text_dim = 0;
  // The root rows' own way into and out of each frame token: a linear embedding of a
  // frame's two root rows added to its spectral features, and a linear head from the
  // token added to the decoder's root rows. Without it the root rows enter only as two
  // of the k + 2 rows the spectral convolutions mix with the highest frequencies, and a
  // model reads its pace from the pose alone: `smd eval denoise` showed x_t's root rows
  // had no effect on the predicted velocity even at t = 50 (docs/MODEL.md), so along the
  // sampler's path, whose early poses are blurred, walks slowed to a stop. False for
  // bundles written before it (their files have no such key); the training presets set it.
  bool root_path = false;
};

struct ShapeAutoencoderConfig {
  int k = 256;
  int latent = 128;  // = StaeConfig::shape_dim
  SpectralCodecConfig codec;
};

// INVALID_ARGUMENT naming the field when a size is out of range (non-positive, latent not
// divisible by heads, ...).
absl::Status ValidateStaeConfig(const StaeConfig& config);
absl::Status ValidateShapeAutoencoderConfig(const ShapeAutoencoderConfig& config);

// JSON objects with one key per field (nested "codec"). Parsing starts from `defaults`
// and overrides the keys present; unknown keys are INVALID_ARGUMENT naming `source` and
// the key, so a typo in a config file is not silently ignored.
std::string StaeConfigToJson(const StaeConfig& config);
absl::StatusOr<StaeConfig> ParseStaeConfig(absl::string_view json, absl::string_view source,
                                           const StaeConfig& defaults = {});
std::string ShapeAutoencoderConfigToJson(const ShapeAutoencoderConfig& config);
absl::StatusOr<ShapeAutoencoderConfig> ParseShapeAutoencoderConfig(
    absl::string_view json, absl::string_view source, const ShapeAutoencoderConfig& defaults = {});

// The bindings behind the functions above, for configs that nest these (train_config).
class JsonFields;
void BindStaeConfig(JsonFields& fields, StaeConfig* config);
void BindShapeAutoencoderConfig(JsonFields& fields, ShapeAutoencoderConfig* config);

}  // namespace smd

#endif  // SMD_CORE_MODEL_MODEL_CONFIG_H_
