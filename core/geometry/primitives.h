// Procedural meshes for tests, benchmarks and examples.
//
//   Mesh sphere = MakeIcosphere(/*subdivisions=*/3, /*radius=*/1.0f);   // 642 vertices
#ifndef SMD_CORE_GEOMETRY_PRIMITIVES_H_
#define SMD_CORE_GEOMETRY_PRIMITIVES_H_

#include "core/geometry/mesh.h"

namespace smd {

// A closed genus-0 sphere: an icosahedron with each triangle split in four `subdivisions`
// times and vertices projected to `radius`. 10 * 4^s + 2 vertices, 20 * 4^s faces.
// REQUIRES: 0 <= subdivisions <= 7.
Mesh MakeIcosphere(int subdivisions, float radius = 1.0f);

}  // namespace smd

#endif  // SMD_CORE_GEOMETRY_PRIMITIVES_H_
