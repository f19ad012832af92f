#include "core/data/sample_export.h"

#include <algorithm>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/data/canonical_motion.h"
#include "core/geometry/obj_io.h"
#include "core/util/status_macros.h"

namespace smd {

absl::StatusOr<int> WriteSampleObjSequence(const SampleRecord& sample, const SpectralBasis& basis,
                                           const Faces& faces, const std::string& out_dir) {
  if (faces.size() > 0 && faces.maxCoeff() >= basis.num_vertices) {
    return absl::InvalidArgumentError(absl::StrCat("export ", sample.sample_id,
                                                   ": faces index past the basis's ",
                                                   basis.num_vertices, " vertices"));
  }
  SMD_ASSIGN_OR_RETURN(FrameBatch world, RestoreWorldMesh(basis, sample.rows, sample.ground_origin));
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  const int frames = static_cast<int>(world.rows());
  const int digits = std::max(3, static_cast<int>(std::to_string(frames - 1).size()));
  Mesh mesh;
  mesh.faces = faces;
  for (int f = 0; f < frames; ++f) {
    mesh.vertices = Eigen::Map<const Vertices>(world.row(f).data(), basis.num_vertices, 3);
    const std::string path =
        (std::filesystem::path(out_dir) / absl::StrFormat("frame_%0*d.obj", digits, f)).string();
    SMD_RETURN_IF_ERROR(WriteObj(path, mesh));
  }
  return frames;
}

}  // namespace smd
