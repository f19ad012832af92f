// Naive surface nets on a rectilinear grid that is mirror-symmetric about x = 0, giving
// a triangle mesh of a field's zero level set whose connectivity is exactly symmetric
// and a vertex mirror map. Private to core/body.
//
//   SymmetricGrid grid = MakeSymmetricGrid(...);
//   SMD_ASSIGN_OR_RETURN(SurfaceNetsMesh net, SymmetricSurfaceNets(grid, field));
//
// Surface nets is a dual method: one vertex per grid cell that the surface crosses, one
// quad per grid edge with a sign change, split into two triangles. The mesh's topology
// depends only on the signs at the samples, so a field sampled symmetrically (samples
// are evaluated for x > 0 and copied to their mirrors) gives a symmetric mesh. Samples
// sit at x = +-h/2, +-3h/2, ...: the cell column straddling x = 0 maps to itself and
// no quad maps to itself, so every quad's diagonal can be chosen mirror-consistently.
#ifndef SMD_CORE_BODY_INTERNAL_SURFACE_NETS_H_
#define SMD_CORE_BODY_INTERNAL_SURFACE_NETS_H_

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "core/geometry/mesh.h"

namespace smd {
namespace body_internal {

// Sample coordinates along each axis, strictly increasing. xs is symmetric:
// xs[i] == -xs[n - 1 - i] with n even (no sample on x = 0).
struct SymmetricGrid {
  std::vector<double> xs, ys, zs;
};

struct SurfaceNetsMesh {
  std::vector<Eigen::Vector3d> positions;  // [N]; mirror pairs are exact reflections
  Faces faces;                             // [M, 3], outward (counter-clockwise) triangles
  std::vector<int> mirror;                 // [N]; an involution; v == mirror[v] on x = 0
};

// Meshes {p : field(p) < 0} (inside is negative). Vertices are the mean of the linear
// edge crossings in their cell. Fails with INVALID_ARGUMENT if the grid is not
// symmetric or too small, or FAILED_PRECONDITION if the field is negative on the grid's
// boundary (the surface must lie strictly inside the grid).
absl::StatusOr<SurfaceNetsMesh> SymmetricSurfaceNets(
    const SymmetricGrid& grid, const std::function<double(const Eigen::Vector3d&)>& field);

}  // namespace body_internal
}  // namespace smd

#endif  // SMD_CORE_BODY_INTERNAL_SURFACE_NETS_H_
