#include "core/spectral/eigensolver.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/geometry/primitives.h"
#include "core/geometry/topology.h"
#include "core/spectral/laplacian.h"
#include "core/spectral/spectral_basis.h"

namespace smd {
namespace {

std::vector<Edge> PathEdges(int n) {
  std::vector<Edge> edges;
  for (int i = 0; i + 1 < n; ++i) edges.push_back({i, i + 1, 1});
  return edges;
}

std::vector<Edge> CycleEdges(int n) {
  std::vector<Edge> edges = PathEdges(n);
  edges.push_back({0, n - 1, 1});
  return edges;
}

std::vector<double> SortedFirst(std::vector<double> values, int k) {
  std::sort(values.begin(), values.end());
  values.resize(k);
  return values;
}

EigenSolverOptions Options(int k, EigenMethod method) {
  EigenSolverOptions options;
  options.k = k;
  options.method = method;
  return options;
}

class EigenMethods : public ::testing::TestWithParam<EigenMethod> {};

TEST_P(EigenMethods, PathGraphEigenvaluesAreAnalytic) {
  const int n = 300, k = 40;
  const auto laplacian = GraphLaplacianFromEdges(PathEdges(n), n);
  absl::StatusOr<Eigenpairs> pairs = SmallestEigenpairs(laplacian, Options(k, GetParam()));
  ASSERT_TRUE(pairs.ok()) << pairs.status();
  std::vector<double> expected;
  for (int j = 0; j < n; ++j) expected.push_back(2.0 - 2.0 * std::cos(M_PI * j / n));
  expected = SortedFirst(expected, k);
  for (int j = 0; j < k; ++j) EXPECT_NEAR(pairs->values(j), expected[j], 1e-6) << "j = " << j;
}

TEST_P(EigenMethods, CycleGraphEigenvaluesAreAnalytic) {
  const int n = 257, k = 31;
  const auto laplacian = GraphLaplacianFromEdges(CycleEdges(n), n);
  absl::StatusOr<Eigenpairs> pairs = SmallestEigenpairs(laplacian, Options(k, GetParam()));
  ASSERT_TRUE(pairs.ok()) << pairs.status();
  std::vector<double> expected;
  for (int j = 0; j < n; ++j) expected.push_back(2.0 - 2.0 * std::cos(2.0 * M_PI * j / n));
  expected = SortedFirst(expected, k);
  for (int j = 0; j < k; ++j) EXPECT_NEAR(pairs->values(j), expected[j], 1e-6) << "j = " << j;
}

TEST_P(EigenMethods, ZeroEigenvaluesCountComponentsAndFirstVectorIsConstant) {
  // Two disjoint spheres: the zero eigenspace has dimension 2.
  const Mesh a = MakeIcosphere(3);
  Mesh two;
  two.vertices.resize(2 * a.num_vertices(), 3);
  two.vertices << a.vertices, a.vertices;
  two.faces.resize(2 * a.num_faces(), 3);
  two.faces << a.faces, (a.faces.array() + a.num_vertices()).matrix();
  int components = 0;
  ConnectedComponents(two.faces, two.num_vertices(), &components);
  ASSERT_EQ(components, 2);
  absl::StatusOr<Eigenpairs> pairs =
      SmallestEigenpairs(GraphLaplacian(two.faces, two.num_vertices()), Options(8, GetParam()));
  ASSERT_TRUE(pairs.ok()) << pairs.status();
  int zeros = 0;
  for (int j = 0; j < 8; ++j) zeros += std::abs(pairs->values(j)) < 1e-8 ? 1 : 0;
  EXPECT_EQ(zeros, components);

  absl::StatusOr<Eigenpairs> one =
      SmallestEigenpairs(GraphLaplacian(a.faces, a.num_vertices()), Options(8, GetParam()));
  ASSERT_TRUE(one.ok()) << one.status();
  EXPECT_NEAR(one->values(0), 0.0, 1e-8);
  EXPECT_GT(one->values(1), 1e-3);
  const double constant = 1.0 / std::sqrt(static_cast<double>(a.num_vertices()));
  for (int v = 0; v < a.num_vertices(); ++v) EXPECT_NEAR(one->vectors(v, 0), constant, 1e-6);
}

TEST_P(EigenMethods, VectorsAreOrthonormalEigenvectorsSortedAscending) {
  const Mesh sphere = MakeIcosphere(3);
  const auto laplacian = GraphLaplacian(sphere.faces, sphere.num_vertices());
  absl::StatusOr<Eigenpairs> pairs = SmallestEigenpairs(laplacian, Options(60, GetParam()));
  ASSERT_TRUE(pairs.ok()) << pairs.status();
  const Eigen::MatrixXd gram = pairs->vectors.transpose() * pairs->vectors;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(60, 60)).cwiseAbs().maxCoeff(), 1e-8);
  const Eigen::MatrixXd residual =
      laplacian * pairs->vectors - pairs->vectors * pairs->values.asDiagonal();
  EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-7);
  for (int j = 1; j < 60; ++j) EXPECT_LE(pairs->values(j - 1), pairs->values(j) + 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Methods, EigenMethods,
                         ::testing::Values(EigenMethod::kSparse, EigenMethod::kDense),
                         [](const ::testing::TestParamInfo<EigenMethod>& info) {
                           return info.param == EigenMethod::kSparse ? "Sparse" : "Dense";
                         });

TEST(Eigensolver, SparseAndDenseAgreeIncludingSignsOnDistinctEigenvalues) {
  const int n = 400, k = 25;
  const auto laplacian = GraphLaplacianFromEdges(PathEdges(n), n);
  absl::StatusOr<Eigenpairs> sparse = SmallestEigenpairs(laplacian, Options(k, EigenMethod::kSparse));
  absl::StatusOr<Eigenpairs> dense = SmallestEigenpairs(laplacian, Options(k, EigenMethod::kDense));
  ASSERT_TRUE(sparse.ok() && dense.ok());
  EXPECT_LT((sparse->values - dense->values).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((sparse->vectors - dense->vectors).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Eigensolver, SameInputGivesIdenticalOutput) {
  const Mesh sphere = MakeIcosphere(3);
  const auto laplacian = GraphLaplacian(sphere.faces, sphere.num_vertices());
  absl::StatusOr<Eigenpairs> a = SmallestEigenpairs(laplacian, Options(50, EigenMethod::kSparse));
  absl::StatusOr<Eigenpairs> b = SmallestEigenpairs(laplacian, Options(50, EigenMethod::kSparse));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->values, b->values);
  EXPECT_EQ(a->vectors, b->vectors);
}

TEST(Eigensolver, CanonicalSignMakesLargestEntryPositive) {
  Eigen::MatrixXd v(3, 2);
  v << 0.1, -0.2, -0.9, 0.5, 0.3, -0.7;
  CanonicalizeSigns(&v);
  EXPECT_GT(v(1, 0), 0);
  EXPECT_GT(v(2, 1), 0);
  EXPECT_DOUBLE_EQ(v(0, 0), -0.1);
}

TEST(Eigensolver, RejectsOutOfRangeK) {
  const auto laplacian = GraphLaplacianFromEdges(PathEdges(10), 10);
  EXPECT_EQ(SmallestEigenpairs(laplacian, Options(0, EigenMethod::kAuto)).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(SmallestEigenpairs(laplacian, Options(11, EigenMethod::kAuto)).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(Laplacian, RowsSumToZeroAndDiagonalIsDegree) {
  const Mesh sphere = MakeIcosphere(2);
  const Eigen::SparseMatrix<double> l = GraphLaplacian(sphere.faces, sphere.num_vertices());
  const Eigen::MatrixXd dense(l);
  EXPECT_LT((dense - dense.transpose()).cwiseAbs().maxCoeff(), 0.0 + 1e-15);
  EXPECT_LT(dense.rowwise().sum().cwiseAbs().maxCoeff(), 1e-12);
  // Icosahedron corners have degree 5, all other vertices 6.
  for (int v = 0; v < 12; ++v) EXPECT_EQ(dense(v, v), 5.0);
  for (int v = 12; v < sphere.num_vertices(); ++v) EXPECT_EQ(dense(v, v), 6.0);
}

}  // namespace
}  // namespace smd
