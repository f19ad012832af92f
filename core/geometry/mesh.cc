#include "core/geometry/mesh.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace smd {

absl::Status ValidateMesh(const Mesh& mesh, absl::string_view source) {
  if (mesh.num_vertices() == 0) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": empty mesh (no vertices)"));
  }
  if (mesh.num_faces() == 0) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": empty mesh (no faces)"));
  }
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(mesh.vertices(v, c))) {
        return absl::InvalidArgumentError(
            absl::StrCat(source, ": vertex ", v, " has a non-finite coordinate"));
      }
    }
  }
  const int n = mesh.num_vertices();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int32_t a = mesh.faces(f, 0), b = mesh.faces(f, 1), c = mesh.faces(f, 2);
    for (int32_t i : {a, b, c}) {
      if (i < 0 || i >= n) {
        return absl::InvalidArgumentError(absl::StrCat(
            source, ": face ", f, " index ", i, " out of range (mesh has ", n, " vertices)"));
      }
    }
    if (a == b || b == c || a == c) {
      return absl::InvalidArgumentError(
          absl::StrCat(source, ": face ", f, " repeats a vertex (", a, " ", b, " ", c, ")"));
    }
  }
  return absl::OkStatus();
}

}  // namespace smd
