#include "core/spectral/eigensolver.h"

#include <lapacke.h>

#include <Eigen/SparseCholesky>
#include <Spectra/SymEigsShiftSolver.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "spdlog/spdlog.h"

namespace smd {
namespace {

// y = (L - sigma I)^-1 x through one sparse LDL^T factorisation, as Spectra's shift-invert
// mode requires. Counts its applications and logs progress every few seconds, since a
// large basis takes tens of seconds.
class ShiftedInverse {
 public:
  using Scalar = double;

  explicit ShiftedInverse(const Eigen::SparseMatrix<double>& matrix) : matrix_(matrix) {}

  Eigen::Index rows() const { return matrix_.rows(); }
  Eigen::Index cols() const { return matrix_.cols(); }

  void set_shift(double sigma) {
    Eigen::SparseMatrix<double> shifted = matrix_;
    for (Eigen::Index i = 0; i < shifted.rows(); ++i) shifted.coeffRef(i, i) -= sigma;
    solver_.compute(shifted);  // AMD ordering by default: fill-in stays small on meshes
    ok_ = solver_.info() == Eigen::Success;
    start_ = last_log_ = std::chrono::steady_clock::now();
  }

  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    y = solver_.solve(x);
    ++applications_;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_log_ > std::chrono::seconds(5)) {
      last_log_ = now;
      spdlog::info("eigensolver: {} Lanczos steps, {:.0f} s", applications_,
                   std::chrono::duration<double>(now - start_).count());
    }
  }

  bool ok() const { return ok_; }
  int applications() const { return applications_; }

 private:
  const Eigen::SparseMatrix<double>& matrix_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver_;
  bool ok_ = false;
  mutable int applications_ = 0;
  std::chrono::steady_clock::time_point start_;
  mutable std::chrono::steady_clock::time_point last_log_;
};

absl::StatusOr<Eigenpairs> SolveDense(const Eigen::SparseMatrix<double>& matrix, int k) {
  const int n = static_cast<int>(matrix.rows());
  Eigen::MatrixXd dense = Eigen::MatrixXd(matrix);  // column-major, LAPACK's layout
  Eigen::VectorXd values(n);
  Eigen::MatrixXd vectors(n, k);
  std::vector<lapack_int> support(2 * static_cast<size_t>(std::max(k, 1)));
  lapack_int found = 0;
  // dsyevr with RANGE='I' computes only eigenpairs 1..k (ascending), by MRRR.
  const lapack_int info = LAPACKE_dsyevr(
      LAPACK_COL_MAJOR, 'V', 'I', 'L', n, dense.data(), n, /*vl=*/0.0, /*vu=*/0.0,
      /*il=*/1, /*iu=*/k, /*abstol=*/0.0, &found, values.data(), vectors.data(), n,
      support.data());
  if (info != 0 || found != k) {
    return absl::InternalError(
        absl::StrCat("dense eigensolver (LAPACK dsyevr) failed: info ", info, ", found ", found,
                     " of ", k, " eigenpairs"));
  }
  Eigenpairs out;
  out.values = values.head(k);
  out.vectors = std::move(vectors);
  out.method = "dense-lapack";
  return out;
}

absl::StatusOr<Eigenpairs> SolveSparse(const Eigen::SparseMatrix<double>& matrix,
                                       const EigenSolverOptions& options) {
  const int n = static_cast<int>(matrix.rows());
  const int k = options.k;
  int subspace = options.subspace > 0 ? options.subspace : k + std::max(k, 64);
  subspace = std::min(subspace, n);
  if (subspace <= k) {
    return absl::InvalidArgumentError(
        absl::StrCat("Lanczos needs a subspace larger than k (k ", k, ", N ", n,
                     "); use the dense method"));
  }
  // Shift just below zero: L - sigma I is then positive definite (L is only
  // semi-definite), and the smallest eigenvalues, including the zero ones, map to the
  // largest 1 / (lambda - sigma). The scale follows the matrix so weighted or scaled
  // Laplacians behave the same.
  const double diagonal_mean = matrix.diagonal().mean();
  const double sigma = -1e-3 * std::max(diagonal_mean, 1e-12);
  ShiftedInverse op(matrix);
  Spectra::SymEigsShiftSolver<ShiftedInverse> solver(op, k, subspace, sigma);
  if (!op.ok()) {
    return absl::InternalError("eigensolver: sparse factorisation of the shifted matrix failed");
  }
  solver.init();  // Spectra's fixed-seed start vector: the result is deterministic
  const Eigen::Index converged =
      solver.compute(Spectra::SortRule::LargestMagn, options.max_restarts, options.tolerance,
                     Spectra::SortRule::SmallestAlge);
  if (solver.info() != Spectra::CompInfo::Successful || converged < k) {
    return absl::InternalError(absl::StrCat("eigensolver: Lanczos converged on ", converged,
                                            " of ", k, " eigenpairs in ", options.max_restarts,
                                            " restarts"));
  }
  Eigenpairs out;
  out.values = solver.eigenvalues();
  out.vectors = solver.eigenvectors();
  out.method = "spectra-shift-invert";
  out.operator_applications = op.applications();
  return out;
}

}  // namespace

void CanonicalizeSigns(Eigen::MatrixXd* vectors) {
  for (Eigen::Index c = 0; c < vectors->cols(); ++c) {
    auto column = vectors->col(c);
    const double largest = column.cwiseAbs().maxCoeff();
    Eigen::Index pick = 0;
    while (std::abs(column(pick)) < largest * (1.0 - 1e-9)) ++pick;
    if (column(pick) < 0) column = -column;
  }
}

absl::StatusOr<Eigenpairs> SmallestEigenpairs(const Eigen::SparseMatrix<double>& matrix,
                                              const EigenSolverOptions& options) {
  const int n = static_cast<int>(matrix.rows());
  if (matrix.rows() != matrix.cols()) {
    return absl::InvalidArgumentError("eigensolver: matrix is not square");
  }
  if (options.k < 1 || options.k > n) {
    return absl::InvalidArgumentError(
        absl::StrCat("eigensolver: k = ", options.k, " is out of range [1, ", n, "]"));
  }
  bool dense = options.method == EigenMethod::kDense;
  if (options.method == EigenMethod::kAuto) {
    dense = n <= options.dense_max_size || options.k > n / 2;
  }
  absl::StatusOr<Eigenpairs> pairs =
      dense ? SolveDense(matrix, options.k) : SolveSparse(matrix, options);
  if (!pairs.ok()) return pairs;
  CanonicalizeSigns(&pairs->vectors);
  return pairs;
}

}  // namespace smd
