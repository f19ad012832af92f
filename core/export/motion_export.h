// Writing a generated motion to the file its name asks for, the one place where the
// output formats are chosen (smd generate and smd-client share it):
//
//   FILE.glb  glTF 2.0 binary, plays in viewers (core/export/motion_gltf.h)
//   FILE.npz  NumPy arrays for Python pipelines (core/export/motion_npz.h)
//   FILE.bvh  the skeleton's motion for animation tools (core/export/motion_bvh.h)
//   DIR/      OBJ sequence DIR/frame_000.obj, ... (anything without one of the above
//             extensions is taken as a directory)
//
//   SMD_RETURN_IF_ERROR(WriteMotion(motion, "out/walk.glb"));
#ifndef SMD_CORE_EXPORT_MOTION_EXPORT_H_
#define SMD_CORE_EXPORT_MOTION_EXPORT_H_

#include <string>

#include "absl/status/status.h"
#include "core/motion/mesh_motion.h"

namespace smd {

// One line for --help texts: the formats WriteMotion understands.
inline constexpr char kMotionOutputHelp[] =
    "FILE.glb (glTF, plays in viewers), FILE.npz (NumPy), FILE.bvh (skeleton) or DIR/ (OBJ "
    "sequence)";

// Writes `motion` to `out` in the format its name selects (above). Errors as the
// format's writer, each naming the file.
absl::Status WriteMotion(const MeshMotion& motion, const std::string& out);

}  // namespace smd

#endif  // SMD_CORE_EXPORT_MOTION_EXPORT_H_
