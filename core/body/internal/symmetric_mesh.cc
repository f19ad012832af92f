#include "core/body/internal/symmetric_mesh.h"

#include <algorithm>
#include <utility>

#include <Eigen/Geometry>

#include "core/geometry/topology.h"

namespace smd {
namespace body_internal {

std::vector<std::vector<int>> VertexNeighbors(const Faces& faces, int n) {
  std::vector<std::vector<int>> ring(static_cast<size_t>(n));
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      ring[faces(f, c)].push_back(faces(f, (c + 1) % 3));
      ring[faces(f, c)].push_back(faces(f, (c + 2) % 3));
    }
  }
  for (auto& r : ring) {
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
  }
  return ring;
}

int CountNonManifoldVertices(const Faces& faces, int n) {
  // The link of vertex v: for each incident face (v, a, b) the directed edge a -> b.
  // A manifold vertex's link edges chain into one cycle through all of them.
  std::vector<std::vector<std::pair<int, int>>> link(static_cast<size_t>(n));
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      link[faces(f, c)].push_back({faces(f, (c + 1) % 3), faces(f, (c + 2) % 3)});
    }
  }
  int bad = 0;
  for (int v = 0; v < n; ++v) {
    auto& edges = link[v];
    if (edges.empty()) continue;  // isolated: not this function's concern
    std::sort(edges.begin(), edges.end());
    bool ok = true;
    for (size_t e = 1; e < edges.size(); ++e) {
      if (edges[e].first == edges[e - 1].first) ok = false;  // two edges leave one vertex
    }
    if (ok) {
      size_t steps = 0;
      int at = edges[0].second;
      while (steps < edges.size()) {
        ++steps;
        auto it = std::lower_bound(edges.begin(), edges.end(), std::make_pair(at, -1));
        if (it == edges.end() || it->first != at) {
          ok = false;  // the chain breaks: a boundary
          break;
        }
        at = it->second;
        if (at == edges[0].second) break;
      }
      if (ok && steps != edges.size()) ok = false;  // closed early: two or more fans
    }
    if (!ok) ++bad;
  }
  return bad;
}

bool KeepLargestComponent(std::vector<Eigen::Vector3d>* positions, Faces* faces,
                          std::vector<int>* mirror) {
  const int n = static_cast<int>(positions->size());
  int count = 0;
  const std::vector<int> label = ConnectedComponents(*faces, n, &count);
  std::vector<int> size(static_cast<size_t>(count), 0);
  for (int v = 0; v < n; ++v) ++size[label[v]];
  const int keep = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
  std::vector<int> new_index(static_cast<size_t>(n), -1);
  std::vector<Eigen::Vector3d> kept_positions;
  for (int v = 0; v < n; ++v) {
    if (label[v] != keep) continue;
    new_index[v] = static_cast<int>(kept_positions.size());
    kept_positions.push_back((*positions)[v]);
  }
  std::vector<int> kept_mirror(kept_positions.size());
  for (int v = 0; v < n; ++v) {
    if (new_index[v] < 0) continue;
    const int m = new_index[(*mirror)[v]];
    if (m < 0) return false;
    kept_mirror[new_index[v]] = m;
  }
  Faces kept_faces(faces->rows(), 3);
  Eigen::Index rows = 0;
  for (Eigen::Index f = 0; f < faces->rows(); ++f) {
    if (label[(*faces)(f, 0)] != keep) continue;
    for (int c = 0; c < 3; ++c) kept_faces(rows, c) = new_index[(*faces)(f, c)];
    ++rows;
  }
  kept_faces.conservativeResize(rows, 3);
  *positions = std::move(kept_positions);
  *faces = std::move(kept_faces);
  *mirror = std::move(kept_mirror);
  return true;
}

std::vector<Eigen::Vector3d> VertexNormals(const std::vector<Eigen::Vector3d>& positions,
                                           const Faces& faces) {
  std::vector<Eigen::Vector3d> normal(positions.size(), Eigen::Vector3d::Zero());
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const Eigen::Vector3d& a = positions[faces(f, 0)];
    const Eigen::Vector3d& b = positions[faces(f, 1)];
    const Eigen::Vector3d& c = positions[faces(f, 2)];
    const Eigen::Vector3d area_normal = (b - a).cross(c - a);  // twice the area
    for (int k = 0; k < 3; ++k) normal[faces(f, k)] += area_normal;
  }
  for (auto& nv : normal) {
    const double len = nv.norm();
    if (len > 0) nv /= len;
  }
  return normal;
}

}  // namespace body_internal
}  // namespace smd
