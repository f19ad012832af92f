#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/geometry/primitives.h"
#include "core/geometry/topology.h"
#include "core/geometry/vertex_groups.h"
#include "core/spectral/basis_cache.h"
#include "core/spectral/basis_file.h"
#include "core/spectral/reconstruction_error.h"
#include "core/spectral/spectral_basis.h"
#include "core/spectral/transform.h"
#include "core/util/file_util.h"
#include "tests/testing/shared_data.h"

namespace smd {
namespace {

using ::testing::HasSubstr;

// A bumpy sphere: something with detail at every frequency, so truncation errors are real.
Mesh BumpySphere(int subdivisions) {
  Mesh mesh = MakeIcosphere(subdivisions);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::RowVector3f p = mesh.vertices.row(v);
    mesh.vertices.row(v) *= 1.0f + 0.1f * std::sin(5 * p.x()) * std::cos(7 * p.y()) +
                            0.03f * std::sin(23 * p.z());
  }
  return mesh;
}

SpectralBasis Basis(const Mesh& mesh, int k) {
  EigenSolverOptions options;
  options.k = k;
  absl::StatusOr<SpectralBasis> basis = ComputeSpectralBasis(mesh, options);
  EXPECT_TRUE(basis.ok()) << basis.status();
  return *basis;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

TEST(SpectralBasis, ColumnsAreOrthonormalInFloat32) {
  const SpectralBasis basis = Basis(BumpySphere(3), 128);
  const Eigen::MatrixXf gram = basis.vectors.transpose() * basis.vectors;
  EXPECT_LT((gram - Eigen::MatrixXf::Identity(128, 128)).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST(SpectralBasis, FullBasisReconstructsExactly) {
  const Mesh mesh = BumpySphere(2);  // 162 vertices
  const SpectralBasis basis = Basis(mesh, mesh.num_vertices());
  absl::StatusOr<Eigen::VectorXf> errors =
      PerVertexReconstructionError(basis, mesh.vertices, mesh.num_vertices());
  ASSERT_TRUE(errors.ok());
  EXPECT_LT(errors->maxCoeff(), 1e-5f);
}

TEST(SpectralBasis, ErrorIsNonIncreasingInK) {
  const Mesh mesh = BumpySphere(3);
  const SpectralBasis basis = Basis(mesh, 400);
  double previous_sq = 1e30, previous_mean = 1e30;
  for (int k : {4, 16, 64, 128, 256, 400}) {
    absl::StatusOr<Eigen::VectorXf> e = PerVertexReconstructionError(basis, mesh.vertices, k);
    ASSERT_TRUE(e.ok());
    // The squared error is a projection residual: non-increasing by construction.
    const double sq = e->squaredNorm();
    EXPECT_LE(sq, previous_sq * (1 + 1e-6)) << "k = " << k;
    const double mean = e->mean();
    EXPECT_LE(mean, previous_mean * (1 + 1e-6)) << "k = " << k;
    previous_sq = sq;
    previous_mean = mean;
  }
}

TEST(BasisFile, RoundTripsExactly) {
  const Mesh mesh = BumpySphere(2);
  const SpectralBasis basis = Basis(mesh, 40);
  const std::string path = TempPath("smd_basis_roundtrip.smdbasis");
  ASSERT_TRUE(SaveSpectralBasis(basis, path).ok());
  absl::StatusOr<SpectralBasis> back =
      LoadSpectralBasis(path, TopologyHash(mesh.faces, mesh.num_vertices()));
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->num_vertices, basis.num_vertices);
  EXPECT_EQ(back->topology_hash, basis.topology_hash);
  EXPECT_EQ(back->eigenvalues, basis.eigenvalues);
  EXPECT_EQ(back->vectors, basis.vectors);
  EXPECT_TRUE(CheckBasisMatchesMesh(*back, mesh).ok());
  std::filesystem::remove(path);
}

TEST(BasisFile, RefusesAnotherTopology) {
  const Mesh mesh = BumpySphere(2);
  const std::string bytes = EncodeSpectralBasis(Basis(mesh, 10));
  const Mesh other = MakeIcosphere(3);
  absl::StatusOr<SpectralBasis> loaded =
      DecodeSpectralBasis(bytes, "b.smdbasis", TopologyHash(other.faces, other.num_vertices()));
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(loaded.status().message()), HasSubstr("b.smdbasis: basis is for topology"));
  absl::StatusOr<SpectralBasis> unchecked = DecodeSpectralBasis(bytes, "b.smdbasis");
  ASSERT_TRUE(unchecked.ok());
  EXPECT_EQ(CheckBasisMatchesMesh(*unchecked, other).code(), absl::StatusCode::kFailedPrecondition);
}

TEST(BasisFile, DetectsEveryFlippedByteAndTruncation) {
  const std::string bytes = EncodeSpectralBasis(Basis(BumpySphere(1), 8));
  // Flip one bit in each region: header, eigenvalues, vectors, checksum.
  for (size_t offset : {size_t{9}, size_t{30}, bytes.size() / 2, bytes.size() - 1}) {
    std::string corrupt = bytes;
    corrupt[offset] ^= 0x10;
    absl::StatusOr<SpectralBasis> loaded = DecodeSpectralBasis(corrupt, "c.smdbasis");
    ASSERT_FALSE(loaded.ok()) << "offset " << offset;
    EXPECT_EQ(loaded.status().code(), absl::StatusCode::kDataLoss);
    EXPECT_THAT(std::string(loaded.status().message()), HasSubstr("c.smdbasis"));
  }
  EXPECT_EQ(DecodeSpectralBasis(bytes.substr(0, bytes.size() - 100), "t").status().code(),
            absl::StatusCode::kDataLoss);
  EXPECT_EQ(DecodeSpectralBasis("not a basis", "t").status().code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(LoadSpectralBasis("/nonexistent.smdbasis").status().code(), absl::StatusCode::kNotFound);
}

TEST(BasisCache, ComputesOnceThenServesSmallerKFromTheCache) {
  const std::string dir = TempPath("smd_basis_cache_test");
  std::filesystem::remove_all(dir);
  const BasisCache cache(dir);
  const Mesh mesh = BumpySphere(3);
  EigenSolverOptions options;
  options.k = 64;
  bool from_cache = true;
  absl::StatusOr<SpectralBasis> first = cache.GetOrCompute(mesh, options, &from_cache);
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_FALSE(from_cache);
  EXPECT_TRUE(std::filesystem::exists(cache.PathFor(first->topology_hash, 64)));

  options.k = 32;
  absl::StatusOr<SpectralBasis> smaller = cache.GetOrCompute(mesh, options, &from_cache);
  ASSERT_TRUE(smaller.ok());
  EXPECT_TRUE(from_cache);
  EXPECT_EQ(smaller->k(), 32);
  EXPECT_EQ(smaller->vectors, first->vectors.leftCols(32));

  // A corrupted entry is replaced, not trusted.
  const std::string path = cache.PathFor(first->topology_hash, 64);
  std::string bytes = *ReadFileToString(path);
  bytes[100] ^= 1;
  ASSERT_TRUE(WriteFileAtomically(path, bytes).ok());
  options.k = 64;
  absl::StatusOr<SpectralBasis> again = cache.GetOrCompute(mesh, options, &from_cache);
  ASSERT_TRUE(again.ok());
  EXPECT_FALSE(from_cache);
  EXPECT_EQ(again->vectors, first->vectors);
  EXPECT_TRUE(LoadSpectralBasis(path).ok());
  std::filesystem::remove_all(dir);
}

// The paper's Figure 3 as numbers, on a real body: the CC0 MakeHuman base mesh.
TEST(SpectralBasis, MakeHumanBodyReconstructionErrorAtK256) {
  SMD_SHARED_FILE_OR_SKIP(obj, "makehuman/3dobjs/base.obj");
  SMD_SHARED_FILE_OR_SKIP(json, "makehuman/mesh_metadata/basemesh_vertex_groups.json");
  absl::StatusOr<Mesh> body = ReadMeshGroup(obj, json, "body");
  ASSERT_TRUE(body.ok()) << body.status();
  const SpectralBasis basis = Basis(*body, 256);
  absl::StatusOr<std::vector<ReconstructionStats>> table =
      ReconstructionTable(basis, body->vertices, {128, 256});
  ASSERT_TRUE(table.ok());
  // Decimetres -> mm. Reference values measured independently: 8.21 mm at k = 256.
  EXPECT_NEAR((*table)[1].mean * 100, 8.21, 0.05);
  EXPECT_GT((*table)[0].mean, (*table)[1].mean);
  EXPECT_GE((*table)[1].max, (*table)[1].p95);
  EXPECT_GE((*table)[1].p95, (*table)[1].mean);
}

}  // namespace
}  // namespace smd
