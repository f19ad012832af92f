// Wavefront OBJ reading and writing for triangle meshes.
//
//   SMD_ASSIGN_OR_RETURN(Mesh body, ReadObj("base.obj"));
//   SMD_RETURN_IF_ERROR(WriteObj("out.obj", body));
//
// Reading keeps `v` and `f` records only: quads and polygons are fan-triangulated,
// negative (relative) indices resolved, `vt`/`vn` references and all other records
// (comments, groups, materials, lines) ignored.
#ifndef SMD_CORE_GEOMETRY_OBJ_IO_H_
#define SMD_CORE_GEOMETRY_OBJ_IO_H_

#include <string>
#include "absl/strings/string_view.h"

#include "absl/status/statusor.h"
#include "core/geometry/mesh.h"

namespace smd {

// Parses OBJ text; `source` names it in errors ("file:line: problem"). Fails with
// INVALID_ARGUMENT on malformed or non-finite numbers, faces of fewer than three
// vertices, index 0, out-of-range or repeated-vertex faces, and empty meshes.
absl::StatusOr<Mesh> ParseObj(absl::string_view text, absl::string_view source);

// Reads and parses `path`; NOT_FOUND if missing.
absl::StatusOr<Mesh> ReadObj(const std::string& path);

// Formats `mesh` as OBJ text (positions with 9 significant digits: float32 round-trips).
std::string FormatObj(const Mesh& mesh);

// Writes `mesh` to `path` atomically.
absl::Status WriteObj(const std::string& path, const Mesh& mesh);

}  // namespace smd

#endif  // SMD_CORE_GEOMETRY_OBJ_IO_H_
