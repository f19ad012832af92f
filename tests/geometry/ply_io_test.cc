#include "core/geometry/ply_io.h"

#include <cstring>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/geometry/mesh_io.h"
#include "core/geometry/primitives.h"

namespace smd {
namespace {

using ::testing::HasSubstr;

constexpr char kAsciiHeader[] =
    "ply\nformat ascii 1.0\ncomment test\nelement vertex 4\nproperty float x\n"
    "property float y\nproperty float z\nproperty uchar red\nelement face 2\n"
    "property list uchar int vertex_indices\nend_header\n";

TEST(PlyIo, ParsesAsciiWithExtraPropertiesAndQuads) {
  const std::string text = std::string(kAsciiHeader) +
                           "0 0 0 255\n1 0 0 0\n1 1 0 0\n0 1 0 7\n4 0 1 2 3\n3 0 2 3\n";
  absl::StatusOr<Mesh> mesh = ParsePly(text, "a.ply");
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->num_vertices(), 4);
  EXPECT_EQ(mesh->num_faces(), 3);
  EXPECT_EQ(mesh->faces.row(1), (Eigen::RowVector3i(0, 2, 3)));
}

TEST(PlyIo, BinaryAndAsciiRoundTripWithColours) {
  const Mesh sphere = MakeIcosphere(/*subdivisions=*/2);
  VertexColors colours(sphere.num_vertices(), 3);
  for (int v = 0; v < sphere.num_vertices(); ++v) colours.row(v) << v % 256, 7, 255 - v % 256;
  for (bool binary : {true, false}) {
    const std::string bytes = FormatPly(sphere, {.binary = binary, .colors = &colours});
    absl::StatusOr<Mesh> back = ParsePly(bytes, "round.ply");
    ASSERT_TRUE(back.ok()) << back.status();
    EXPECT_EQ(back->faces, sphere.faces);
    EXPECT_EQ(back->vertices, sphere.vertices);
  }
}

TEST(PlyIo, ReadsDoubleAndOtherIntegerTypes) {
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\n"
      "property double y\nproperty double z\nelement face 1\n"
      "property list uint8 uint16 vertex_index\nend_header\n";
  const double xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  bytes.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  bytes += static_cast<char>(3);
  const uint16_t idx[3] = {0, 1, 2};
  bytes.append(reinterpret_cast<const char*>(idx), sizeof idx);
  absl::StatusOr<Mesh> mesh = ParsePly(bytes, "d.ply");
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->faces.row(0), (Eigen::RowVector3i(0, 1, 2)));
  EXPECT_FLOAT_EQ(mesh->vertices(1, 0), 1.0f);
}

struct BadPly {
  const char* name;
  std::string bytes;
  const char* message;
};

class PlyBadInput : public ::testing::TestWithParam<BadPly> {};

TEST_P(PlyBadInput, FailsNamingFileAndProblem) {
  absl::StatusOr<Mesh> mesh = ParsePly(GetParam().bytes, "bad.ply");
  ASSERT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(mesh.status().message()), HasSubstr(GetParam().message));
}

std::string Ascii(const std::string& body) { return std::string(kAsciiHeader) + body; }

std::string TruncatedBinary() {
  const std::string full = FormatPly(MakeIcosphere(0), {.binary = true});
  return full.substr(0, full.size() - 5);
}

// Header lines: 1 ply .. 11 end_header, so the body starts at line 12.
INSTANTIATE_TEST_SUITE_P(
    Cases, PlyBadInput,
    ::testing::Values(
        BadPly{"malformed_number", Ascii("0 0 0 1\n1 zz 0 0\n1 1 0 0\n0 1 0 0\n3 0 1 2\n3 0 2 3\n"),
               "bad.ply:13: vertex 1: malformed number 'zz'"},
        BadPly{"nan", Ascii("0 0 0 1\n1 nan 0 0\n1 1 0 0\n0 1 0 0\n3 0 1 2\n3 0 2 3\n"),
               "bad.ply:13: vertex 1: coordinate is not finite"},
        BadPly{"out_of_range", Ascii("0 0 0 1\n1 0 0 0\n1 1 0 0\n0 1 0 0\n3 0 1 2\n3 0 2 9\n"),
               "bad.ply:17: face 1: vertex index 9 out of range"},
        BadPly{"repeated_vertex", Ascii("0 0 0 1\n1 0 0 0\n1 1 0 0\n0 1 0 0\n3 0 1 1\n3 0 2 3\n"),
               "bad.ply:16: face 0: face repeats vertex 1"},
        BadPly{"short_line", Ascii("0 0 0 1\n1 0\n"), "bad.ply:13: vertex 1: missing value"},
        BadPly{"truncated_binary", TruncatedBinary(), "file is truncated"},
        BadPly{"big_endian", "ply\nformat binary_big_endian 1.0\nend_header\n",
               "binary_big_endian PLY is not supported"},
        BadPly{"not_ply", "solid stl\n", "not a PLY file"},
        BadPly{"no_end_header", "ply\nformat ascii 1.0\n", "no end_header"},
        BadPly{"empty", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n", "empty mesh (no vertices)"}),
    [](const ::testing::TestParamInfo<BadPly>& info) { return std::string(info.param.name); });

TEST(MeshIo, DispatchesOnExtensionAndRejectsOthers) {
  const Mesh sphere = MakeIcosphere(1);
  const auto dir = std::filesystem::temp_directory_path();
  for (const char* name : {"smd_io_test.obj", "smd_io_test.PLY"}) {
    const std::string path = (dir / name).string();
    ASSERT_TRUE(WriteMesh(path, sphere).ok());
    absl::StatusOr<Mesh> back = ReadMesh(path);
    ASSERT_TRUE(back.ok()) << back.status();
    EXPECT_EQ(back->faces, sphere.faces);
    std::filesystem::remove(path);
  }
  absl::StatusOr<Mesh> stl = ReadMesh("body.stl");
  ASSERT_FALSE(stl.ok());
  EXPECT_THAT(std::string(stl.status().message()), HasSubstr("unsupported mesh format '.stl'"));
}

}  // namespace
}  // namespace smd
