// Triangle meshes: float32 vertex positions and int32 faces, row-major so that the
// memory layout is the packed [N, 3] layout of files, tensors and the wire format.
//
//   Mesh mesh;
//   mesh.vertices.resize(3, 3);
//   mesh.vertices << 0, 0, 0,  1, 0, 0,  0, 1, 0;
//   mesh.faces.resize(1, 3);
//   mesh.faces << 0, 1, 2;
//   SMD_RETURN_IF_ERROR(ValidateMesh(mesh, "example"));
#ifndef SMD_CORE_GEOMETRY_MESH_H_
#define SMD_CORE_GEOMETRY_MESH_H_

#include <cstdint>
#include "absl/strings/string_view.h"

#include <Eigen/Core>

#include "absl/status/status.h"

namespace smd {

using Vertices = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;  // [N, 3]
using Faces = Eigen::Matrix<int32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;   // [M, 3]

struct Mesh {
  Vertices vertices;  // units are the source's (smd's own bodies: metres, +Y up)
  Faces faces;        // counter-clockwise triangles, indices into vertices

  int num_vertices() const { return static_cast<int>(vertices.rows()); }
  int num_faces() const { return static_cast<int>(faces.rows()); }
};

// OK if `mesh` has at least one vertex and one face, every coordinate is finite, every
// face index is in [0, N) and no face repeats a vertex. Otherwise INVALID_ARGUMENT whose
// message starts with `source` and names the first offending vertex or face.
absl::Status ValidateMesh(const Mesh& mesh, absl::string_view source);

}  // namespace smd

#endif  // SMD_CORE_GEOMETRY_MESH_H_
