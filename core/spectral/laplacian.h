// The combinatorial graph Laplacian L = D - A of a mesh's vertex graph (paper §3.2):
// A has a 1 for every unique undirected edge, D is the diagonal of vertex degrees.
//
//   Eigen::SparseMatrix<double> L = GraphLaplacian(mesh.faces, mesh.num_vertices());
#ifndef SMD_CORE_SPECTRAL_LAPLACIAN_H_
#define SMD_CORE_SPECTRAL_LAPLACIAN_H_

#include <Eigen/SparseCore>

#include "core/geometry/mesh.h"

namespace smd {

// Symmetric, positive semi-definite, rows summing to zero; isolated vertices get an
// all-zero row. REQUIRES: faces index into [0, num_vertices).
Eigen::SparseMatrix<double> GraphLaplacian(const Faces& faces, int num_vertices);

}  // namespace smd

#endif  // SMD_CORE_SPECTRAL_LAPLACIAN_H_
