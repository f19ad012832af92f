// Fuzzes the training config files (core/train/train_config.h: `smd train` and
// `smd train-shape` JSON over presets, nesting the model configs). Input byte 0 picks the
// parser. A config that parses must re-parse from its own JSON to the same JSON, and
// validating it must not crash.
#include <cstdint>

#include "core/train/train_config.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const absl::string_view text = smd::fuzz::AsText(data + 1, size - 1);
  if ((data[0] & 1) == 0) {
    absl::StatusOr<smd::TrainConfig> c = smd::ParseTrainConfig(text, "train.json");
    if (!c.ok()) return 0;
    (void)smd::ValidateTrainConfig(*c);
    const std::string json = smd::TrainConfigToJson(*c);
    absl::StatusOr<smd::TrainConfig> again = smd::ParseTrainConfig(json, "formatted.json");
    SMD_FUZZ_CHECK(again.ok() && smd::TrainConfigToJson(*again) == json, "TrainConfig round trip");
  } else {
    absl::StatusOr<smd::ShapeTrainConfig> c = smd::ParseShapeTrainConfig(text, "shape.json");
    if (!c.ok()) return 0;
    (void)smd::ValidateShapeTrainConfig(*c);
    const std::string json = smd::ShapeTrainConfigToJson(*c);
    absl::StatusOr<smd::ShapeTrainConfig> again = smd::ParseShapeTrainConfig(json, "formatted.json");
    SMD_FUZZ_CHECK(again.ok() && smd::ShapeTrainConfigToJson(*again) == json,
                   "ShapeTrainConfig round trip");
  }
  return 0;
}
