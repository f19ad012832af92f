#include "core/geometry/obj_io.h"

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/geometry/primitives.h"

namespace smd {
namespace {

using ::testing::HasSubstr;

TEST(ObjIo, ParsesTrianglesQuadsPolygonsAndIgnoresOtherRecords) {
  const char* text =
      "# a comment\n"
      "mtllib x.mtl\n"
      "o thing\n"
      "v 0 0 0\n"
      "v 1 0 0   # trailing comment\n"
      "v 1 1 0 0.5 0.5 0.5\n"  // colour extension
      "v 0 1 0\n"
      "v 0.5 1.5 0\n"
      "vt 0 0\nvn 0 0 1\n"
      "g quad\nusemtl m\ns off\n"
      "f 1/1/1 2/1/1 3/1/1 4/1/1\n"  // quad -> 2 triangles
      "f 3//1 5//1 4//1\n"
      "f 1 2 3 4 5\n";  // pentagon -> 3 triangles
  absl::StatusOr<Mesh> mesh = ParseObj(text, "test.obj");
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->num_vertices(), 5);
  ASSERT_EQ(mesh->num_faces(), 6);
  EXPECT_EQ(mesh->faces.row(0), (Eigen::RowVector3i(0, 1, 2)));
  EXPECT_EQ(mesh->faces.row(1), (Eigen::RowVector3i(0, 2, 3)));
  EXPECT_EQ(mesh->faces.row(2), (Eigen::RowVector3i(2, 4, 3)));
  EXPECT_EQ(mesh->faces.row(5), (Eigen::RowVector3i(0, 3, 4)));
  EXPECT_FLOAT_EQ(mesh->vertices(4, 1), 1.5f);
}

TEST(ObjIo, ResolvesNegativeIndicesRelativeToVerticesSoFar) {
  absl::StatusOr<Mesh> mesh = ParseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n"
                                       "v 5 5 5\nf -4 -1 -2\n", "neg.obj");
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->faces.row(0), (Eigen::RowVector3i(0, 1, 2)));
  EXPECT_EQ(mesh->faces.row(1), (Eigen::RowVector3i(0, 3, 2)));
}

struct BadObj {
  const char* name;
  const char* text;
  const char* message;
};

class ObjBadInput : public ::testing::TestWithParam<BadObj> {};

TEST_P(ObjBadInput, FailsNamingFileLineAndProblem) {
  absl::StatusOr<Mesh> mesh = ParseObj(GetParam().text, "bad.obj");
  ASSERT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(mesh.status().message()), HasSubstr(GetParam().message));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ObjBadInput,
    ::testing::Values(
        BadObj{"malformed_number", "v 0 0 0\nv 1 x 0\n", "bad.obj:2: malformed vertex coordinate 'x'"},
        BadObj{"trailing_garbage", "v 0 0 0\nv 1 2.5q 0\n", "bad.obj:2: malformed vertex coordinate '2.5q'"},
        BadObj{"nan", "v 0 0 0\nv nan 0 0\n", "bad.obj:2: vertex coordinate is not finite"},
        BadObj{"inf", "v 0 0 0\nv 0 inf 0\n", "bad.obj:2: vertex coordinate is not finite"},
        BadObj{"short_vertex", "v 0 0\n", "bad.obj:1: vertex needs 3 coordinates"},
        BadObj{"out_of_range", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 4\n", "bad.obj:5: face index 4 out of range"},
        BadObj{"relative_before_first", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", "bad.obj:4: relative face index -4"},
        BadObj{"zero_index", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "bad.obj:4: face index 0"},
        BadObj{"repeated_vertex", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2\n", "bad.obj:4: face repeats vertex 2"},
        BadObj{"two_vertex_face", "v 0 0 0\nv 1 0 0\nf 1 2\n", "bad.obj:3: face has 2 vertices"},
        BadObj{"malformed_index", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 b 3\n", "bad.obj:4: malformed face index 'b'"},
        BadObj{"no_vertices", "# nothing\n", "bad.obj: empty mesh (no vertices)"},
        BadObj{"no_faces", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "bad.obj: empty mesh (no faces)"}),
    [](const ::testing::TestParamInfo<BadObj>& info) { return std::string(info.param.name); });

TEST(ObjIo, MissingFileIsNotFoundAndNamesThePath) {
  absl::StatusOr<Mesh> mesh = ReadObj("/nonexistent/dir/body.obj");
  ASSERT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(mesh.status().message()), HasSubstr("/nonexistent/dir/body.obj"));
}

TEST(ObjIo, WriteThenReadRoundTripsExactly) {
  const Mesh sphere = MakeIcosphere(/*subdivisions=*/2, /*radius=*/0.37f);
  const std::string path =
      (std::filesystem::temp_directory_path() / "smd_obj_roundtrip.obj").string();
  ASSERT_TRUE(WriteObj(path, sphere).ok());
  absl::StatusOr<Mesh> back = ReadObj(path);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->faces, sphere.faces);
  EXPECT_EQ(back->vertices, sphere.vertices);  // %.9g round-trips float32 exactly
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace smd
