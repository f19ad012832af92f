// Fuzzes the JSON config parsers: the network configs (core/model/model_config.h) through
// the generic field binding (core/util/json_fields.h). Input byte 0 picks the parser. A
// config that parses must re-parse from its own JSON to the same JSON.
#include <cstdint>

#include "core/model/model_config.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const absl::string_view text = smd::fuzz::AsText(data + 1, size - 1);
  if (data[0] & 1) {
    absl::StatusOr<smd::StaeConfig> c = smd::ParseStaeConfig(text, "stae.json");
    if (!c.ok()) return 0;
    (void)smd::ValidateStaeConfig(*c);
    const std::string json = smd::StaeConfigToJson(*c);
    absl::StatusOr<smd::StaeConfig> again = smd::ParseStaeConfig(json, "formatted.json");
    SMD_FUZZ_CHECK(again.ok() && smd::StaeConfigToJson(*again) == json, "StaeConfig round trip");
  } else {
    absl::StatusOr<smd::ShapeAutoencoderConfig> c = smd::ParseShapeAutoencoderConfig(text, "shape.json");
    if (!c.ok()) return 0;
    (void)smd::ValidateShapeAutoencoderConfig(*c);
    const std::string json = smd::ShapeAutoencoderConfigToJson(*c);
    absl::StatusOr<smd::ShapeAutoencoderConfig> again =
        smd::ParseShapeAutoencoderConfig(json, "formatted.json");
    SMD_FUZZ_CHECK(again.ok() && smd::ShapeAutoencoderConfigToJson(*again) == json,
                   "ShapeAutoencoderConfig round trip");
  }
  return 0;
}
