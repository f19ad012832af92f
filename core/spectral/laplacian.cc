#include "core/spectral/laplacian.h"

#include <algorithm>
#include <utility>
#include <vector>


namespace smd {

Eigen::SparseMatrix<double> GraphLaplacian(const Faces& faces, int num_vertices) {
  return GraphLaplacianFromEdges(UniqueEdges(faces), num_vertices);
}

Eigen::SparseMatrix<double> GraphLaplacianFromEdges(const std::vector<Edge>& input_edges,
                                                    int num_vertices) {
  std::vector<std::pair<int32_t, int32_t>> unique;
  unique.reserve(input_edges.size());
  for (const Edge& e : input_edges) unique.emplace_back(std::min(e.a, e.b), std::max(e.a, e.b));
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(unique.size() * 4);
  for (const auto& [a, b] : unique) {
    triplets.emplace_back(a, b, -1.0);
    triplets.emplace_back(b, a, -1.0);
    triplets.emplace_back(a, a, 1.0);  // duplicates are summed: the degree
    triplets.emplace_back(b, b, 1.0);
  }
  Eigen::SparseMatrix<double> laplacian(num_vertices, num_vertices);
  laplacian.setFromTriplets(triplets.begin(), triplets.end());
  return laplacian;
}

}  // namespace smd
