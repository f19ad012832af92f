#include "core/geometry/submesh.h"

#include "absl/strings/str_cat.h"

namespace smd {

absl::StatusOr<SubMesh> SelectVertices(const Mesh& mesh, const std::vector<int>& indices) {
  const int n = mesh.num_vertices();
  std::vector<int> new_index(static_cast<size_t>(n), -1);
  for (int i : indices) {
    if (i < 0 || i >= n) {
      return absl::InvalidArgumentError(absl::StrCat(
          "vertex selection: index ", i, " out of range (mesh has ", n, " vertices)"));
    }
    new_index[i] = 0;
  }
  SubMesh out;
  for (int v = 0; v < n; ++v) {
    if (new_index[v] < 0) continue;
    new_index[v] = static_cast<int>(out.source_index.size());
    out.source_index.push_back(v);
  }
  out.mesh.vertices.resize(static_cast<Eigen::Index>(out.source_index.size()), 3);
  for (size_t i = 0; i < out.source_index.size(); ++i) {
    out.mesh.vertices.row(static_cast<Eigen::Index>(i)) = mesh.vertices.row(out.source_index[i]);
  }
  std::vector<int32_t> kept;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int a = new_index[mesh.faces(f, 0)], b = new_index[mesh.faces(f, 1)],
              c = new_index[mesh.faces(f, 2)];
    if (a < 0 || b < 0 || c < 0) continue;
    kept.insert(kept.end(), {a, b, c});
  }
  if (kept.empty()) {
    return absl::InvalidArgumentError("vertex selection: no face has all its vertices selected");
  }
  out.mesh.faces = Eigen::Map<const Faces>(kept.data(), static_cast<Eigen::Index>(kept.size() / 3), 3);
  return out;
}

}  // namespace smd
