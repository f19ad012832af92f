#include "core/spectral/transform.h"

#include "absl/strings/str_cat.h"

namespace smd {
namespace {

// [F, R * 3] row-major (frame, row, axis) <-> [R, 3F] column-major (row; frame, axis):
// the layout in which a whole batch is one matrix product with U or U^T.
Eigen::MatrixXf FramesToColumns(const FrameBatch& frames, Eigen::Index rows) {
  const Eigen::Index f_count = frames.rows();
  Eigen::MatrixXf columns(rows, 3 * f_count);
  for (Eigen::Index f = 0; f < f_count; ++f) {
    Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>> frame(
        frames.row(f).data(), rows, 3);
    columns.middleCols(3 * f, 3) = frame;
  }
  return columns;
}

FrameBatch ColumnsToFrames(const Eigen::MatrixXf& columns) {
  const Eigen::Index rows = columns.rows();
  const Eigen::Index f_count = columns.cols() / 3;
  FrameBatch frames(f_count, rows * 3);
  for (Eigen::Index f = 0; f < f_count; ++f) {
    Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>> frame(
        frames.row(f).data(), rows, 3);
    frame = columns.middleCols(3 * f, 3);
  }
  return frames;
}

}  // namespace

absl::StatusOr<Coefficients> SpectralForward(const SpectralBasis& basis, const Vertices& vertices) {
  if (vertices.rows() != basis.num_vertices) {
    return absl::InvalidArgumentError(absl::StrCat("spectral forward: mesh has ", vertices.rows(),
                                                   " vertices, basis ", basis.num_vertices));
  }
  return Coefficients(basis.vectors.transpose() * vertices);
}

absl::StatusOr<Vertices> SpectralInverse(const SpectralBasis& basis,
                                         const Coefficients& coefficients) {
  if (coefficients.rows() > basis.k()) {
    return absl::InvalidArgumentError(absl::StrCat("spectral inverse: ", coefficients.rows(),
                                                   " coefficients, basis has k = ", basis.k()));
  }
  return Vertices(basis.vectors.leftCols(coefficients.rows()) * coefficients);
}

absl::StatusOr<FrameBatch> SpectralForwardFrames(const SpectralBasis& basis,
                                                 const FrameBatch& frames) {
  if (frames.cols() != Eigen::Index{basis.num_vertices} * 3) {
    return absl::InvalidArgumentError(
        absl::StrCat("spectral forward: frames have ", frames.cols(), " values, expected N * 3 = ",
                     Eigen::Index{basis.num_vertices} * 3));
  }
  const Eigen::MatrixXf columns = FramesToColumns(frames, basis.num_vertices);
  return ColumnsToFrames(basis.vectors.transpose() * columns);
}

absl::StatusOr<FrameBatch> SpectralInverseFrames(const SpectralBasis& basis,
                                                 const FrameBatch& coefficients) {
  if (coefficients.cols() % 3 != 0 || coefficients.cols() / 3 > basis.k()) {
    return absl::InvalidArgumentError(
        absl::StrCat("spectral inverse: frames have ", coefficients.cols(),
                     " values, expected k' * 3 with k' <= ", basis.k()));
  }
  const Eigen::Index k = coefficients.cols() / 3;
  const Eigen::MatrixXf columns = FramesToColumns(coefficients, k);
  return ColumnsToFrames(basis.vectors.leftCols(k) * columns);
}

}  // namespace smd
