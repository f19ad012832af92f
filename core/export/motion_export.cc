#include "core/export/motion_export.h"

#include "absl/strings/match.h"
#include "core/export/motion_bvh.h"
#include "core/export/motion_gltf.h"
#include "core/export/motion_npz.h"
#include "core/geometry/obj_sequence.h"

namespace smd {

absl::Status WriteMotion(const MeshMotion& motion, const std::string& out) {
  if (absl::EndsWithIgnoreCase(out, ".glb")) return WriteMotionGlb(motion, out);
  if (absl::EndsWithIgnoreCase(out, ".npz")) return WriteMotionNpz(motion, out);
  if (absl::EndsWithIgnoreCase(out, ".bvh")) return WriteMotionBvh(motion, out);
  return WriteObjSequence(motion.vertices, motion.faces, out).status();
}

}  // namespace smd
