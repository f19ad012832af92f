// Fuzzes the OBJ parser (core/geometry/obj_io.h): any bytes either fail with a Status or
// give a mesh that ValidateMesh accepts and that survives FormatObj -> ParseObj.
#include <cstdint>

#include "core/geometry/mesh.h"
#include "core/geometry/obj_io.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  absl::StatusOr<smd::Mesh> mesh = smd::ParseObj(smd::fuzz::AsText(data, size), "fuzz.obj");
  if (!mesh.ok()) return 0;
  SMD_FUZZ_CHECK(smd::ValidateMesh(*mesh, "fuzz.obj").ok(), "ParseObj returns valid meshes");
  absl::StatusOr<smd::Mesh> again = smd::ParseObj(smd::FormatObj(*mesh), "formatted.obj");
  SMD_FUZZ_CHECK(again.ok(), "FormatObj output parses");
  SMD_FUZZ_CHECK(again->num_vertices() == mesh->num_vertices() &&
                     again->faces == mesh->faces,
                 "FormatObj -> ParseObj keeps the mesh");
  return 0;
}
