// The k smallest eigenpairs of a sparse symmetric positive semi-definite matrix (a graph
// Laplacian), sorted ascending, with orthonormal eigenvectors and a deterministic sign.
//
//   EigenSolverOptions options;
//   options.k = 1024;
//   SMD_ASSIGN_OR_RETURN(Eigenpairs pairs, SmallestEigenpairs(laplacian, options));
//
// Two paths: Spectra's restarted Lanczos in shift-invert mode (the Laplacian shifted just
// below zero is positive definite, so one sparse Cholesky factorisation serves every
// iteration and the wanted low end of the spectrum becomes the dominant one), and a dense
// LAPACK decomposition for small matrices or when k is close to N (Lanczos needs
// k < N and gains nothing there).
#ifndef SMD_CORE_SPECTRAL_EIGENSOLVER_H_
#define SMD_CORE_SPECTRAL_EIGENSOLVER_H_

#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "absl/status/statusor.h"

namespace smd {

enum class EigenMethod { kAuto, kSparse, kDense };

struct EigenSolverOptions {
  int k = 0;  // number of eigenpairs wanted, 1 <= k <= N
  EigenMethod method = EigenMethod::kAuto;
  // kAuto picks dense when N <= this or when k > N / 2.
  int dense_max_size = 2000;
  // Lanczos subspace size; 0 picks min(N, k + max(k, 64)) (Spectra's advice is >= 2k;
  // measured on the 13,380-vertex body, 2k converges in the fewest restarts).
  int subspace = 0;
  int max_restarts = 500;
  double tolerance = 1e-9;  // relative, on the shift-inverted eigenvalues
};

struct Eigenpairs {
  Eigen::VectorXd values;   // [k], ascending
  Eigen::MatrixXd vectors;  // [N, k], orthonormal columns
  std::string method;       // "spectra-shift-invert" or "dense-lapack"
  int operator_applications = 0;  // Lanczos only: linear solves performed
};

// INVALID_ARGUMENT if k is out of range or the matrix is not square; INTERNAL if Lanczos
// does not converge within max_restarts (the message says how many pairs did).
absl::StatusOr<Eigenpairs> SmallestEigenpairs(const Eigen::SparseMatrix<double>& matrix,
                                              const EigenSolverOptions& options);

// Flips each column so that its entry of largest magnitude is positive (ties, within a
// relative 1e-9, go to the lowest index). Eigenvectors are defined only up to sign;
// this makes bases reproducible and comparable across runs.
void CanonicalizeSigns(Eigen::MatrixXd* vectors);

}  // namespace smd

#endif  // SMD_CORE_SPECTRAL_EIGENSOLVER_H_
