// The combinatorial graph Laplacian L = D - A of a mesh's vertex graph (paper §3.2):
// A has a 1 for every unique undirected edge, D is the diagonal of vertex degrees.
//
//   Eigen::SparseMatrix<double> L = GraphLaplacian(mesh.faces, mesh.num_vertices());
#ifndef SMD_CORE_SPECTRAL_LAPLACIAN_H_
#define SMD_CORE_SPECTRAL_LAPLACIAN_H_

#include <Eigen/SparseCore>

#include <vector>

#include "core/geometry/mesh.h"
#include "core/geometry/topology.h"

namespace smd {

// Symmetric, positive semi-definite, rows summing to zero; isolated vertices get an
// all-zero row. REQUIRES: faces index into [0, num_vertices).
Eigen::SparseMatrix<double> GraphLaplacian(const Faces& faces, int num_vertices);

// The same for an explicit edge list (any graph, e.g. a path or a cycle); duplicate
// edges count once. REQUIRES: a != b, both in [0, num_vertices).
Eigen::SparseMatrix<double> GraphLaplacianFromEdges(const std::vector<Edge>& edges,
                                                    int num_vertices);

}  // namespace smd

#endif  // SMD_CORE_SPECTRAL_LAPLACIAN_H_
