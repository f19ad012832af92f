#include "core/data/sample_export.h"

#include "absl/strings/str_cat.h"
#include "core/data/canonical_motion.h"
#include "core/geometry/obj_sequence.h"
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
  return WriteObjSequence(world, faces, out_dir);
}

}  // namespace smd
