// Selecting part of a mesh (e.g. MakeHuman's `body` vertex group) with faces re-indexed.
//
//   SMD_ASSIGN_OR_RETURN(SubMesh body, SelectVertices(base, group_indices));
//   // body.mesh has only the selected vertices; body.source_index maps back.
#ifndef SMD_CORE_GEOMETRY_SUBMESH_H_
#define SMD_CORE_GEOMETRY_SUBMESH_H_

#include <vector>

#include "absl/status/statusor.h"
#include "core/geometry/mesh.h"

namespace smd {

struct SubMesh {
  Mesh mesh;                      // selected vertices in ascending source order
  std::vector<int> source_index;  // source vertex of each selected vertex
};

// Keeps the vertices in `indices` (any order, duplicates ignored) and the faces whose three
// vertices are all kept. INVALID_ARGUMENT if an index is out of range or no face remains.
absl::StatusOr<SubMesh> SelectVertices(const Mesh& mesh, const std::vector<int>& indices);

}  // namespace smd

#endif  // SMD_CORE_GEOMETRY_SUBMESH_H_
