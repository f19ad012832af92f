// Fuzzes the PLY parser (core/geometry/ply_io.h), ASCII and binary: any bytes either fail
// with a Status or give a mesh that ValidateMesh accepts and that survives FormatPly ->
// ParsePly in both encodings.
#include <cstdint>

#include "core/geometry/mesh.h"
#include "core/geometry/ply_io.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  absl::StatusOr<smd::Mesh> mesh = smd::ParsePly(smd::fuzz::AsText(data, size), "fuzz.ply");
  if (!mesh.ok()) return 0;
  SMD_FUZZ_CHECK(smd::ValidateMesh(*mesh, "fuzz.ply").ok(), "ParsePly returns valid meshes");
  for (bool binary : {true, false}) {
    absl::StatusOr<smd::Mesh> again =
        smd::ParsePly(smd::FormatPly(*mesh, {.binary = binary}), "formatted.ply");
    SMD_FUZZ_CHECK(again.ok(), "FormatPly output parses");
    SMD_FUZZ_CHECK(again->faces == mesh->faces, "FormatPly -> ParsePly keeps the faces");
  }
  return 0;
}
