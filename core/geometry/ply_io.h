// Stanford PLY reading and writing for triangle meshes (ASCII and binary little-endian).
//
//   SMD_ASSIGN_OR_RETURN(Mesh mesh, ReadPly("scan.ply"));
//   SMD_RETURN_IF_ERROR(WritePly("error.ply", mesh, {.colors = &colors}));
//
// Reading takes the `vertex` element's x/y/z and the `face` element's vertex_indices (or
// vertex_index) list, fan-triangulating polygons; other elements and properties are
// skipped. Big-endian files are refused with a clear error.
#ifndef SMD_CORE_GEOMETRY_PLY_IO_H_
#define SMD_CORE_GEOMETRY_PLY_IO_H_

#include <cstdint>
#include <string>
#include "absl/strings/string_view.h"

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "core/geometry/mesh.h"

namespace smd {

using VertexColors = Eigen::Matrix<uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor>;  // [N, 3] RGB

struct PlyWriteOptions {
  bool binary = true;                     // binary little-endian, else ASCII
  const VertexColors* colors = nullptr;   // optional per-vertex colour; rows == N
};

// Parses PLY bytes; `source` names them in errors ("file:line: problem" for ASCII,
// "file: vertex 12: problem" for binary). INVALID_ARGUMENT on a malformed header,
// malformed, truncated or non-finite values, bad faces and empty meshes.
absl::StatusOr<Mesh> ParsePly(absl::string_view bytes, absl::string_view source);

absl::StatusOr<Mesh> ReadPly(const std::string& path);

// REQUIRES: options.colors is null or has mesh.num_vertices() rows.
std::string FormatPly(const Mesh& mesh, const PlyWriteOptions& options = {});

absl::Status WritePly(const std::string& path, const Mesh& mesh,
                      const PlyWriteOptions& options = {});

}  // namespace smd

#endif  // SMD_CORE_GEOMETRY_PLY_IO_H_
