// Fuzzes the dataset manifest parser (core/data/dataset_format.h: ParseManifest): any
// text either fails with a Status or gives a manifest whose counts are the file's own
// numbers (not wrapped into an int) and whose JSON re-parses to the same manifest.
#include <cstdint>

#include <nlohmann/json.hpp>

#include "core/data/dataset_format.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const absl::string_view text = smd::fuzz::AsText(data, size);
  absl::StatusOr<smd::DatasetManifest> m = smd::ParseManifest(text, "manifest.json");
  if (!m.ok()) return 0;
  const nlohmann::json doc = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  SMD_FUZZ_CHECK(doc.is_object(), "a manifest is a JSON object");
  SMD_FUZZ_CHECK(doc["k"].get<int64_t>() == m->k, "k as written");
  SMD_FUZZ_CHECK(doc["num_vertices"].get<int64_t>() == m->num_vertices, "num_vertices as written");
  SMD_FUZZ_CHECK(doc["window"].get<int64_t>() == m->window, "window as written");
  SMD_FUZZ_CHECK(doc["stride"].get<int64_t>() == m->stride, "stride as written");
  const std::string json = smd::ManifestToJson(*m);
  absl::StatusOr<smd::DatasetManifest> again = smd::ParseManifest(json, "formatted.json");
  SMD_FUZZ_CHECK(again.ok(), "ManifestToJson output parses");
  SMD_FUZZ_CHECK(smd::ManifestToJson(*again) == json, "ManifestToJson -> ParseManifest is stable");
  return 0;
}
