// Mesh files by extension: .obj and .ply.
//
//   SMD_ASSIGN_OR_RETURN(Mesh mesh, ReadMesh(path));   // OBJ or PLY
#ifndef SMD_CORE_GEOMETRY_MESH_IO_H_
#define SMD_CORE_GEOMETRY_MESH_IO_H_

#include <string>

#include "absl/status/statusor.h"
#include "core/geometry/mesh.h"
#include "core/geometry/ply_io.h"

namespace smd {

// Reads an .obj or .ply file (case-insensitive extension); INVALID_ARGUMENT for any
// other extension.
absl::StatusOr<Mesh> ReadMesh(const std::string& path);

// Writes .obj or .ply (binary) by extension; colours only for .ply.
absl::Status WriteMesh(const std::string& path, const Mesh& mesh,
                       const VertexColors* colors = nullptr);

}  // namespace smd

#endif  // SMD_CORE_GEOMETRY_MESH_IO_H_
