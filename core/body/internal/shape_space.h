// The procedural body's linear shape space: each component is a displacement field on
// the template, built from per-bone affine deformations (scaling along or across a
// bone, or uniformly about its joint) blended by the skinning weights, plus smooth
// localized bulges along the surface normal (breasts, belly, buttocks). Private to
// core/body.
//
//   SMD_ASSIGN_OR_RETURN(ShapeSpace s, BuildShapeSpace(positions, mirror, canonical,
//                                                      weights, joints));
//   // s.shapedirs: [N * 3, S]; s.components: [S]
#ifndef SMD_CORE_BODY_INTERNAL_SHAPE_SPACE_H_
#define SMD_CORE_BODY_INTERNAL_SHAPE_SPACE_H_

#include <vector>

#include <Eigen/Core>

#include "core/body/body_model.h"
#include "core/body/internal/body_mesher.h"

namespace smd {
namespace body_internal {

struct ShapeSpace {
  Eigen::MatrixXd shapedirs;                // [N * 3, S], metres per unit coefficient
  std::vector<ShapeComponent> components;   // [S]
};

// `mesh` holds the calibrated template (soles on y = 0, crown at y = 1.70), `weights`
// its [N, 24] skinning weights and `joints` the [24] joint centres in the same frame.
// Every component keeps the lowest template vertex on the ground, and is exactly
// mirror-symmetric (the displacement of a mirror vertex is the reflected displacement).
ShapeSpace BuildShapeSpace(const BodyMesh& mesh, const Eigen::MatrixXd& weights,
                           const std::vector<Eigen::Vector3d>& joints);

}  // namespace body_internal
}  // namespace smd

#endif  // SMD_CORE_BODY_INTERNAL_SHAPE_SPACE_H_
