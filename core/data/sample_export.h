// Viewing a dataset sample: its world-space meshes as a numbered OBJ sequence.
//
//   SMD_ASSIGN_OR_RETURN(SampleRecord s, dataset.FindSample("procedural/s0003/walk/001@0"));
//   SMD_ASSIGN_OR_RETURN(int n, WriteSampleObjSequence(s, basis, body.faces, "out/clip"));
//   // out/clip/frame_000.obj ... frame_<n-1>.obj
#ifndef SMD_CORE_DATA_SAMPLE_EXPORT_H_
#define SMD_CORE_DATA_SAMPLE_EXPORT_H_

#include <string>

#include "absl/status/statusor.h"
#include "core/data/dataset_format.h"
#include "core/geometry/mesh.h"
#include "core/spectral/spectral_basis.h"

namespace smd {

// Restores the sample's meshes (RestoreWorldMesh with its ground origin, so a clip's
// windows line up in world space) and writes DIR/frame_000.obj, frame_001.obj, ...
// (zero-padded to at least 3 digits), creating DIR. Returns the number of frames.
// INVALID_ARGUMENT if the sample's k exceeds the basis's or faces index past the basis's
// vertex count; file errors as WriteObj.
absl::StatusOr<int> WriteSampleObjSequence(const SampleRecord& sample, const SpectralBasis& basis,
                                           const Faces& faces, const std::string& out_dir);

}  // namespace smd

#endif  // SMD_CORE_DATA_SAMPLE_EXPORT_H_
