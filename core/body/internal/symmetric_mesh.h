// Small mesh utilities for building the procedural body: vertex neighbourhoods,
// non-manifold vertex detection, keeping the largest component while carrying a mirror
// map along, and area-weighted normals. Private to core/body.
//
//   std::vector<std::vector<int>> rings = VertexNeighbors(faces, n);
//   if (CountNonManifoldVertices(faces, n) > 0) ...;
#ifndef SMD_CORE_BODY_INTERNAL_SYMMETRIC_MESH_H_
#define SMD_CORE_BODY_INTERNAL_SYMMETRIC_MESH_H_

#include <vector>

#include <Eigen/Core>

#include "core/geometry/mesh.h"

namespace smd {
namespace body_internal {

// Sorted one-ring neighbours of every vertex. REQUIRES: faces index into [0, n).
std::vector<std::vector<int>> VertexNeighbors(const Faces& faces, int n);

// Vertices whose incident faces do not form one closed fan (a pinch where two sheets
// touch, or a boundary vertex). 0 for a closed 2-manifold.
// REQUIRES: faces index into [0, n).
int CountNonManifoldVertices(const Faces& faces, int n);

// Drops every vertex and face outside the largest connected component (ties: the one
// holding the lowest vertex index), renumbering in order. `mirror` is remapped; fails
// (returns false) if a kept vertex's mirror is dropped.
bool KeepLargestComponent(std::vector<Eigen::Vector3d>* positions, Faces* faces,
                          std::vector<int>* mirror);

// Area-weighted unit vertex normals, [N].
std::vector<Eigen::Vector3d> VertexNormals(const std::vector<Eigen::Vector3d>& positions,
                                           const Faces& faces);

// Makes `values` (one per vertex) mirror-exact: for each vertex with x > 0 the mirror
// takes `reflect(value)`; vertices on the mirror plane (mirror[v] == v) take
// `center(value)`. The canonical side is given by `canonical[v]`.
template <typename T, typename Reflect, typename Center>
void MirrorFromCanonical(const std::vector<int>& mirror, const std::vector<bool>& canonical,
                         std::vector<T>* values, Reflect reflect, Center center) {
  for (size_t v = 0; v < mirror.size(); ++v) {
    const int m = mirror[v];
    if (m == static_cast<int>(v)) {
      (*values)[v] = center((*values)[v]);
    } else if (canonical[v]) {
      (*values)[m] = reflect((*values)[v]);
    }
  }
}

}  // namespace body_internal
}  // namespace smd

#endif  // SMD_CORE_BODY_INTERNAL_SYMMETRIC_MESH_H_
