#include "core/spectral/transform.h"

#include <torch/torch.h>

#include <gtest/gtest.h>

#include "core/geometry/primitives.h"
#include "core/spectral/tensor_transform.h"

namespace smd {
namespace {

class Transform : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh_ = MakeIcosphere(3);
    EigenSolverOptions options;
    options.k = 64;
    absl::StatusOr<SpectralBasis> basis = ComputeSpectralBasis(mesh_, options);
    ASSERT_TRUE(basis.ok()) << basis.status();
    basis_ = *basis;
    // A few "frames": the sphere stretched differently per frame.
    frames_.resize(5, mesh_.num_vertices() * 3);
    for (int f = 0; f < 5; ++f) {
      Vertices v = mesh_.vertices;
      v.col(1) *= 1.0f + 0.2f * f;
      v.col(0).array() += 0.1f * f;
      frames_.row(f) = Eigen::Map<const Eigen::RowVectorXf>(v.data(), v.size());
    }
  }
  Mesh mesh_;
  SpectralBasis basis_;
  FrameBatch frames_;
};

TEST_F(Transform, ForwardIsUTransposeVAndInverseIsUC) {
  absl::StatusOr<Coefficients> c = SpectralForward(basis_, mesh_.vertices);
  ASSERT_TRUE(c.ok());
  const Eigen::MatrixXf expected = basis_.vectors.transpose() * Eigen::MatrixXf(mesh_.vertices);
  EXPECT_LT((Eigen::MatrixXf(*c) - expected).cwiseAbs().maxCoeff(), 1e-5f);
  absl::StatusOr<Vertices> v = SpectralInverse(basis_, *c);
  ASSERT_TRUE(v.ok());
  EXPECT_LT((Eigen::MatrixXf(*v) - basis_.vectors * expected).cwiseAbs().maxCoeff(), 1e-5f);
  // A level of detail: fewer coefficients use the first eigenvectors only.
  absl::StatusOr<Vertices> coarse = SpectralInverse(basis_, Coefficients(c->topRows(16)));
  ASSERT_TRUE(coarse.ok());
  EXPECT_LT((Eigen::MatrixXf(*coarse) - basis_.vectors.leftCols(16) * expected.topRows(16))
                .cwiseAbs().maxCoeff(), 1e-5f);
}

TEST_F(Transform, BatchEqualsPerFrame) {
  absl::StatusOr<FrameBatch> coefficients = SpectralForwardFrames(basis_, frames_);
  ASSERT_TRUE(coefficients.ok());
  ASSERT_EQ(coefficients->cols(), 64 * 3);
  absl::StatusOr<FrameBatch> back = SpectralInverseFrames(basis_, *coefficients);
  ASSERT_TRUE(back.ok());
  for (int f = 0; f < 5; ++f) {
    const Vertices v = Eigen::Map<const Vertices>(frames_.row(f).data(), mesh_.num_vertices(), 3);
    const Coefficients single = *SpectralForward(basis_, v);
    const Coefficients batched = Eigen::Map<const Coefficients>(coefficients->row(f).data(), 64, 3);
    EXPECT_LT((single - batched).cwiseAbs().maxCoeff(), 1e-5f);
    const Vertices single_back = *SpectralInverse(basis_, single);
    const Vertices batched_back = Eigen::Map<const Vertices>(back->row(f).data(), mesh_.num_vertices(), 3);
    EXPECT_LT((single_back - batched_back).cwiseAbs().maxCoeff(), 1e-5f);
  }
}

TEST_F(Transform, RejectsWrongSizes) {
  EXPECT_EQ(SpectralForward(basis_, Vertices::Zero(10, 3)).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(SpectralInverse(basis_, Coefficients::Zero(65, 3)).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(SpectralForwardFrames(basis_, FrameBatch::Zero(2, 30)).status().code(),
            absl::StatusCode::kInvalidArgument);
}

void CheckTensorMatchesEigen(const SpectralBasis& basis, const FrameBatch& frames,
                             const torch::Device& device) {
  const int n = basis.num_vertices;
  absl::StatusOr<torch::Tensor> u = BasisTensor(basis, device);
  ASSERT_TRUE(u.ok()) << u.status();
  EXPECT_EQ(u->sizes(), (std::vector<int64_t>{n, 64}));
  const torch::Tensor verts =
      torch::from_blob(const_cast<float*>(frames.data()), {frames.rows(), n, 3}).to(device);
  absl::StatusOr<torch::Tensor> c = SpectralForwardTensor(*u, verts);
  ASSERT_TRUE(c.ok()) << c.status();
  const FrameBatch expected = *SpectralForwardFrames(basis, frames);
  const torch::Tensor expected_t = torch::from_blob(const_cast<float*>(expected.data()),
                                                    {frames.rows(), 64, 3});
  EXPECT_LT((c->cpu() - expected_t).abs().max().item<float>(), 1e-4f);
  absl::StatusOr<torch::Tensor> v = SpectralInverseTensor(*u, *c);
  ASSERT_TRUE(v.ok());
  const FrameBatch expected_v = *SpectralInverseFrames(basis, expected);
  const torch::Tensor expected_vt = torch::from_blob(const_cast<float*>(expected_v.data()),
                                                     {frames.rows(), n, 3});
  EXPECT_LT((v->cpu() - expected_vt).abs().max().item<float>(), 1e-4f);
  // k' < k for level of detail, and a single unbatched mesh.
  absl::StatusOr<torch::Tensor> coarse = SpectralInverseTensor(*u, c->narrow(1, 0, 16)[0]);
  ASSERT_TRUE(coarse.ok());
  EXPECT_EQ(coarse->sizes(), (std::vector<int64_t>{n, 3}));
  // Wrong shapes are errors, not exceptions.
  EXPECT_EQ(SpectralForwardTensor(*u, torch::zeros({2, n + 1, 3}, device)).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(SpectralInverseTensor(*u, torch::zeros({2, 65, 3}, device)).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST_F(Transform, TensorMatchesEigenOnCpu) { CheckTensorMatchesEigen(basis_, frames_, torch::kCPU); }

// CTest label "cuda" (tests/cuda_labels.cmake): skipped where no CUDA device is present.
TEST_F(Transform, TensorMatchesEigenOnCuda) {
  if (!torch::cuda::is_available()) {
    GTEST_SKIP() << "no CUDA device: this test compares the spectral transform on CUDA with "
                    "Eigen's (ctest -L cuda on a GPU machine)";
  }
  CheckTensorMatchesEigen(basis_, frames_, torch::kCUDA);
}

}  // namespace
}  // namespace smd
