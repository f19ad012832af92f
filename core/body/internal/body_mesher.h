// Turns the procedural body's signed distance field into its template mesh: symmetric
// surface nets, projection onto the zero level set, light tangential smoothing, and the
// topology checks that the template must pass (one closed genus-0 manifold without
// pinched vertices). Private to core/body.
//
//   const BodySdf sdf;
//   SMD_ASSIGN_OR_RETURN(BodyMesh mesh, MeshBody(sdf, /*target_vertices=*/7000));
#ifndef SMD_CORE_BODY_INTERNAL_BODY_MESHER_H_
#define SMD_CORE_BODY_INTERNAL_BODY_MESHER_H_

#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "core/body/internal/body_sdf.h"
#include "core/geometry/mesh.h"

namespace smd {
namespace body_internal {

struct BodyMesh {
  std::vector<Eigen::Vector3d> positions;  // [N] metres; mirror pairs exact reflections
  Faces faces;                             // [M, 3] outward triangles
  std::vector<int> mirror;                 // [N] involution
  std::vector<bool> canonical;             // [N] x > 0 or on the mirror plane
  double grid_spacing = 0;                 // metres, the coarse grid step that was used
};

// Searches the grid step (deterministically) for a mesh of about `target_vertices`
// (within 4%) that passes the topology checks. Fails with INTERNAL if no step in the
// search does.
// REQUIRES: 1000 <= target_vertices <= 100000.
absl::StatusOr<BodyMesh> MeshBody(const BodySdf& sdf, int target_vertices);

}  // namespace body_internal
}  // namespace smd

#endif  // SMD_CORE_BODY_INTERNAL_BODY_MESHER_H_
