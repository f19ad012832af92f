#include "core/spectral/laplacian.h"

#include <vector>

#include "core/geometry/topology.h"

namespace smd {

Eigen::SparseMatrix<double> GraphLaplacian(const Faces& faces, int num_vertices) {
  const std::vector<Edge> edges = UniqueEdges(faces);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(edges.size() * 4);
  for (const Edge& e : edges) {
    triplets.emplace_back(e.a, e.b, -1.0);
    triplets.emplace_back(e.b, e.a, -1.0);
    triplets.emplace_back(e.a, e.a, 1.0);  // duplicates are summed: the degree
    triplets.emplace_back(e.b, e.b, 1.0);
  }
  Eigen::SparseMatrix<double> laplacian(num_vertices, num_vertices);
  laplacian.setFromTriplets(triplets.begin(), triplets.end());
  return laplacian;
}

}  // namespace smd
