#include "core/geometry/obj_sequence.h"

#include <algorithm>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/geometry/obj_io.h"
#include "core/util/status_macros.h"

namespace smd {

absl::StatusOr<int> WriteObjSequence(const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& frames, const Faces& faces,
                                     const std::string& out_dir) {
  const int num_vertices = static_cast<int>(frames.cols() / 3);
  if (faces.size() > 0 && faces.maxCoeff() >= num_vertices) {
    return absl::InvalidArgumentError(
        absl::StrCat(out_dir, ": faces index past the sequence's ", num_vertices, " vertices"));
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return absl::PermissionDeniedError(absl::StrCat(out_dir, ": ", ec.message()));
  const int count = static_cast<int>(frames.rows());
  const int digits = std::max(3, static_cast<int>(std::to_string(std::max(0, count - 1)).size()));
  Mesh mesh;
  mesh.faces = faces;
  for (int f = 0; f < count; ++f) {
    mesh.vertices = Eigen::Map<const Vertices>(frames.row(f).data(), num_vertices, 3);
    const std::string path =
        (std::filesystem::path(out_dir) / absl::StrFormat("frame_%0*d.obj", digits, f)).string();
    SMD_RETURN_IF_ERROR(WriteObj(path, mesh));
  }
  return count;
}

}  // namespace smd
