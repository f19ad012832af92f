// Mesh topology: unique edges, connected components, a report of manifoldness, and the
// topology hash that ties spectral bases and models to one face list.
//
//   TopologyReport r = AnalyzeTopology(mesh);
//   if (r.boundary_edges > 0) ...;
//   uint64_t id = TopologyHash(mesh.faces, mesh.num_vertices());
#ifndef SMD_CORE_GEOMETRY_TOPOLOGY_H_
#define SMD_CORE_GEOMETRY_TOPOLOGY_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/geometry/mesh.h"

namespace smd {

struct Edge {
  int32_t a;  // a < b
  int32_t b;
  int32_t face_count;  // 1: boundary, 2: interior manifold, > 2: non-manifold
};

// The unique undirected edges of `faces`, sorted by (a, b).
// REQUIRES: faces index into [0, num_vertices).
std::vector<Edge> UniqueEdges(const Faces& faces);

struct TopologyReport {
  int vertices = 0;
  int faces = 0;
  int edges = 0;
  int components = 0;         // connected components, isolated vertices included
  int isolated_vertices = 0;  // vertices in no face
  int boundary_edges = 0;     // edges of exactly one face
  int nonmanifold_edges = 0;  // edges of three or more faces
  int euler_characteristic = 0;  // V - E + F (2 for a closed genus-0 surface)

  bool closed_manifold() const { return boundary_edges == 0 && nonmanifold_edges == 0; }
  std::string ToString() const;  // one line, for logs and the CLI
};

// REQUIRES: ValidateMesh(mesh) is OK.
TopologyReport AnalyzeTopology(const Mesh& mesh);

// Component id in [0, components) of every vertex, numbered in order of first vertex.
std::vector<int> ConnectedComponents(const Faces& faces, int num_vertices, int* components);

// A 64-bit FNV-1a hash of the vertex count and the face list (int32 little-endian).
// Two meshes share spectral bases and models only if their hashes match.
uint64_t TopologyHash(const Faces& faces, int num_vertices);

}  // namespace smd

#endif  // SMD_CORE_GEOMETRY_TOPOLOGY_H_
