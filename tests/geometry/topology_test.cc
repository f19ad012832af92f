#include "core/geometry/topology.h"

#include <gtest/gtest.h>

#include "core/geometry/mesh.h"
#include "core/geometry/primitives.h"
#include "core/geometry/submesh.h"

namespace smd {
namespace {

TEST(Topology, IcosphereIsAClosedGenusZeroManifold) {
  const Mesh sphere = MakeIcosphere(/*subdivisions=*/3);
  const TopologyReport r = AnalyzeTopology(sphere);
  EXPECT_EQ(r.vertices, 642);
  EXPECT_EQ(r.faces, 1280);
  EXPECT_EQ(r.edges, 1920);
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_EQ(r.nonmanifold_edges, 0);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_TRUE(r.closed_manifold());
}

TEST(Topology, CountsBoundaryNonManifoldComponentsAndIsolatedVertices) {
  Mesh mesh;
  // Three triangles sharing edge 0-1 (non-manifold), a separate triangle, a lone vertex.
  mesh.vertices.setZero(8, 3);
  mesh.faces.resize(4, 3);
  mesh.faces << 0, 1, 2, 1, 0, 3, 0, 1, 4, 5, 6, 7;
  // Vertex 7 is used; add an isolated vertex by growing the vertex array.
  mesh.vertices.conservativeResize(9, 3);
  mesh.vertices.row(8).setZero();
  const TopologyReport r = AnalyzeTopology(mesh);
  EXPECT_EQ(r.nonmanifold_edges, 1);
  EXPECT_EQ(r.boundary_edges, 6 + 3);
  EXPECT_EQ(r.components, 3);
  EXPECT_EQ(r.isolated_vertices, 1);
  EXPECT_EQ(r.euler_characteristic, 9 - 10 + 4);
  EXPECT_FALSE(r.closed_manifold());
}

TEST(Topology, HashDependsOnFacesAndVertexCountOnly) {
  Mesh a = MakeIcosphere(2);
  Mesh b = a;
  b.vertices *= 3.0f;  // same topology, other shape
  EXPECT_EQ(TopologyHash(a.faces, a.num_vertices()), TopologyHash(b.faces, b.num_vertices()));
  b.faces.row(0) = b.faces.row(0).reverse().eval();
  EXPECT_NE(TopologyHash(a.faces, a.num_vertices()), TopologyHash(b.faces, b.num_vertices()));
  EXPECT_NE(TopologyHash(a.faces, a.num_vertices()), TopologyHash(a.faces, a.num_vertices() + 1));
}

TEST(Submesh, SelectsVerticesAndReindexesFaces) {
  const Mesh sphere = MakeIcosphere(2);
  std::vector<int> upper;
  for (int v = 0; v < sphere.num_vertices(); ++v) {
    if (sphere.vertices(v, 1) > 0.0f) upper.push_back(v);
  }
  absl::StatusOr<SubMesh> cap = SelectVertices(sphere, upper);
  ASSERT_TRUE(cap.ok()) << cap.status();
  EXPECT_EQ(cap->mesh.num_vertices(), static_cast<int>(upper.size()));
  EXPECT_TRUE(ValidateMesh(cap->mesh, "cap").ok());
  for (int f = 0; f < cap->mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int local = cap->mesh.faces(f, c);
      EXPECT_EQ(cap->mesh.vertices.row(local), sphere.vertices.row(cap->source_index[local]));
    }
  }
  const TopologyReport r = AnalyzeTopology(cap->mesh);
  EXPECT_GT(r.boundary_edges, 0);  // an open cap
  EXPECT_EQ(r.euler_characteristic, 1);  // a disc

  EXPECT_FALSE(SelectVertices(sphere, {sphere.num_vertices()}).ok());
  EXPECT_FALSE(SelectVertices(sphere, {0}).ok());  // no face survives
}

TEST(ValidateMesh, RejectsBadFacesAndCoordinates) {
  Mesh mesh = MakeIcosphere(0);
  EXPECT_TRUE(ValidateMesh(mesh, "m").ok());
  Mesh bad = mesh;
  bad.faces(3, 1) = 12;
  EXPECT_NE(ValidateMesh(bad, "m").message().find("face 3 index 12 out of range"), std::string::npos);
  bad = mesh;
  bad.faces(2, 2) = bad.faces(2, 0);
  EXPECT_NE(ValidateMesh(bad, "m").message().find("face 2 repeats a vertex"), std::string::npos);
  bad = mesh;
  bad.vertices(5, 2) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(ValidateMesh(bad, "m").message().find("vertex 5 has a non-finite"), std::string::npos);
  bad = Mesh{};
  EXPECT_NE(ValidateMesh(bad, "m").message().find("empty mesh"), std::string::npos);
}

}  // namespace
}  // namespace smd
