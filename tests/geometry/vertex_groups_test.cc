#include "core/geometry/vertex_groups.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/geometry/obj_io.h"
#include "core/geometry/submesh.h"
#include "core/geometry/topology.h"
#include "tests/testing/shared_data.h"

namespace smd {
namespace {

using ::testing::HasSubstr;

TEST(VertexGroups, ParsesInclusiveRanges) {
  absl::StatusOr<VertexGroups> groups =
      ParseVertexGroups(R"({"body": [[0, 3], [7, 7]], "empty": []})", "g.json");
  ASSERT_TRUE(groups.ok()) << groups.status();
  EXPECT_EQ(groups->at("body"), (std::vector<int>{0, 1, 2, 3, 7}));
  EXPECT_TRUE(groups->at("empty").empty());
}

TEST(VertexGroups, RejectsMalformedInput) {
  EXPECT_THAT(std::string(ParseVertexGroups("[1,2]", "g.json").status().message()),
              HasSubstr("g.json: not a JSON object"));
  EXPECT_THAT(std::string(ParseVertexGroups(R"({"a": [[5, 2]]})", "g.json").status().message()),
              HasSubstr("group 'a' has a range"));
  EXPECT_THAT(std::string(ParseVertexGroups("{oops", "g.json").status().message()),
              HasSubstr("g.json"));
}

TEST(VertexGroups, MakeHumanBodyGroupIsOneClosedComponent) {
  SMD_SHARED_FILE_OR_SKIP(obj, "makehuman/3dobjs/base.obj");
  SMD_SHARED_FILE_OR_SKIP(json, "makehuman/mesh_metadata/basemesh_vertex_groups.json");
  absl::StatusOr<Mesh> base = ReadObj(obj);
  ASSERT_TRUE(base.ok()) << base.status();
  EXPECT_EQ(base->num_vertices(), 19158);
  absl::StatusOr<VertexGroups> groups = ReadVertexGroups(json);
  ASSERT_TRUE(groups.ok()) << groups.status();
  absl::StatusOr<Mesh> body = ReadMeshGroup(obj, json, "body");
  ASSERT_TRUE(body.ok()) << body.status();
  const TopologyReport r = AnalyzeTopology(*body);
  EXPECT_EQ(r.vertices, 13380);
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.isolated_vertices, 0);
  EXPECT_TRUE(r.closed_manifold());
  EXPECT_EQ(ReadMeshGroup(obj, json, "no-such-group").status().code(), absl::StatusCode::kNotFound);
  // The MakeHuman body: 16.9 decimetres tall.
  const float height = body->vertices.col(1).maxCoeff() - body->vertices.col(1).minCoeff();
  EXPECT_NEAR(height, 16.9f, 0.3f);
}

}  // namespace
}  // namespace smd
