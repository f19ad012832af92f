#include "core/geometry/topology.h"

#include <algorithm>
#include <numeric>

#include "absl/strings/str_cat.h"

namespace smd {

std::vector<Edge> UniqueEdges(const Faces& faces) {
  std::vector<std::pair<int32_t, int32_t>> half;
  half.reserve(static_cast<size_t>(faces.rows()) * 3);
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int32_t u = faces(f, c), v = faces(f, (c + 1) % 3);
      half.emplace_back(std::min(u, v), std::max(u, v));
    }
  }
  std::sort(half.begin(), half.end());
  std::vector<Edge> edges;
  for (size_t i = 0; i < half.size();) {
    size_t j = i;
    while (j < half.size() && half[j] == half[i]) ++j;
    edges.push_back({half[i].first, half[i].second, static_cast<int32_t>(j - i)});
    i = j;
  }
  return edges;
}

std::vector<int> ConnectedComponents(const Faces& faces, int num_vertices, int* components) {
  std::vector<int> parent(static_cast<size_t>(num_vertices));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];  // path halving
    return x;
  };
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    for (int c = 1; c < 3; ++c) {
      const int a = find(faces(f, 0)), b = find(faces(f, c));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<int> label(static_cast<size_t>(num_vertices), -1);
  std::vector<int> root_label(static_cast<size_t>(num_vertices), -1);
  int count = 0;
  for (int v = 0; v < num_vertices; ++v) {
    const int root = find(v);
    if (root_label[root] < 0) root_label[root] = count++;
    label[v] = root_label[root];
  }
  if (components != nullptr) *components = count;
  return label;
}

TopologyReport AnalyzeTopology(const Mesh& mesh) {
  TopologyReport r;
  r.vertices = mesh.num_vertices();
  r.faces = mesh.num_faces();
  const std::vector<Edge> edges = UniqueEdges(mesh.faces);
  r.edges = static_cast<int>(edges.size());
  for (const Edge& e : edges) {
    if (e.face_count == 1) ++r.boundary_edges;
    if (e.face_count > 2) ++r.nonmanifold_edges;
  }
  std::vector<bool> used(static_cast<size_t>(r.vertices), false);
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
    for (int c = 0; c < 3; ++c) used[mesh.faces(f, c)] = true;
  }
  r.isolated_vertices = static_cast<int>(std::count(used.begin(), used.end(), false));
  ConnectedComponents(mesh.faces, r.vertices, &r.components);
  r.euler_characteristic = r.vertices - r.edges + r.faces;
  return r;
}

std::string TopologyReport::ToString() const {
  return absl::StrCat(vertices, " vertices, ", faces, " faces, ", edges, " edges, ",
                      components, " component(s), ", isolated_vertices, " isolated vertices, ",
                      boundary_edges, " boundary edges, ", nonmanifold_edges,
                      " non-manifold edges, Euler characteristic ", euler_characteristic);
}

uint64_t TopologyHash(const Faces& faces, int num_vertices) {
  uint64_t h = 14695981039346656037ull;  // FNV-1a offset basis
  auto mix = [&h](const void* data, size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) {
      h ^= p[i];
      h *= 1099511628211ull;  // FNV prime
    }
  };
  const int32_t n = num_vertices;
  mix(&n, sizeof n);
  mix(faces.data(), static_cast<size_t>(faces.size()) * sizeof(int32_t));
  return h;
}

}  // namespace smd
