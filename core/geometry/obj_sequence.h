// A mesh sequence as numbered OBJ files, the simplest thing every 3D tool opens:
// DIR/frame_000.obj, frame_001.obj, ... (zero-padded to at least 3 digits).
#ifndef SMD_CORE_GEOMETRY_OBJ_SEQUENCE_H_
#define SMD_CORE_GEOMETRY_OBJ_SEQUENCE_H_

#include <string>

#include "absl/status/statusor.h"
#include "core/geometry/mesh.h"
#include <Eigen/Core>

namespace smd {

// frames: [F, N * 3] world vertices (frame, vertex, axis). Creates DIR; each file is
// written atomically. INVALID_ARGUMENT if a face indexes past N. Returns F.
absl::StatusOr<int> WriteObjSequence(const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& frames, const Faces& faces,
                                     const std::string& out_dir);

}  // namespace smd

#endif  // SMD_CORE_GEOMETRY_OBJ_SEQUENCE_H_
