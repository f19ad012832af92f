#include "core/motion/internal/pelvis_height.h"

#include <algorithm>

#include <cmath>
#include <vector>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace smd {
namespace motion_internal {
namespace {

// Weights, in units where a leg angle's second difference of 0.1 rad costs 0.01: 1 cm of
// pelvis second difference costs as much, and so do 10 cm below the preferred height
// (without it the pelvis sinks into a crouch, where knees are least sensitive). Measured
// on walks and runs: a weaker preference lets the run's ankles leave their limits; a
// stiffer or looser pelvis (30 or 300) makes the legs rougher.
// Tuned at the dataset's default 20 fps.
constexpr float kTunedFps = 20.0f;
constexpr float kHeightWeight = 100.0f;
constexpr float kPreferredWeight = 1.0f;
// Levenberg damping: the linearisation of the knee angle in the height is poor near full
// extension, so each step stays short. 8 iterations converge (20 change nothing measured).
constexpr float kDamping = 1.0f;
constexpr int kIterations = 8;

// Second-difference operator on n samples, (n - 2) x n, rows [1 -2 1].
Eigen::SparseMatrix<float> SecondDifference(int n) {
  std::vector<Eigen::Triplet<float>> t;
  for (int i = 0; i + 2 < n; ++i) {
    t.emplace_back(i, i, 1.0f);
    t.emplace_back(i, i + 1, -2.0f);
    t.emplace_back(i, i + 2, 1.0f);
  }
  Eigen::SparseMatrix<float> d(std::max(n - 2, 0), n);
  d.setFromTriplets(t.begin(), t.end());
  return d;
}

}  // namespace

std::vector<float> SmoothPelvisHeights(const std::vector<float>& limit,
                                       const std::vector<float>& preferred,
                                       const std::vector<float>& initial, float fps,
                                       const LegAnglesAtHeight& leg_angles) {
  const int n = static_cast<int>(initial.size());
  std::vector<float> h = initial;
  if (n < 3) return h;
  // Second differences shrink with the square of the frame interval; the smoothness
  // terms are rescaled so the balance against the preferred height is the same at any fps.
  const float rate = std::pow(fps / kTunedFps, 4.0f);
  const float eps = 1e-3f;  // metres, finite-difference step (downwards: always reachable)
  const Eigen::SparseMatrix<float> d2 = SecondDifference(n);
  const Eigen::SparseMatrix<float> dtd = rate * Eigen::SparseMatrix<float>(d2.transpose() * d2);
  Eigen::SparseMatrix<float> identity(n, n);
  identity.setIdentity();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<float>> solver;
  for (int it = 0; it < kIterations; ++it) {
    // Angles and their derivative with respect to each frame's own height.
    const int m = static_cast<int>(leg_angles(0, h[0]).size());
    Eigen::MatrixXf a(n, m), g(n, m);
    for (int f = 0; f < n; ++f) {
      const Eigen::VectorXf a0 = leg_angles(f, h[f]);
      const Eigen::VectorXf a1 = leg_angles(f, h[f] - eps);
      a.row(f) = a0.transpose();
      g.row(f) = ((a0 - a1) / eps).transpose();
    }
    // Normal equations of the problem linearised about h (Gauss-Newton, damped).
    Eigen::Map<const Eigen::VectorXf> hv(h.data(), n), pv(preferred.data(), n);
    Eigen::SparseMatrix<float> lhs = kHeightWeight * dtd + (kPreferredWeight + kDamping) * identity;
    Eigen::VectorXf rhs = -kHeightWeight * (dtd * hv) - kPreferredWeight * (hv - pv);
    for (int c = 0; c < m; ++c) {
      const Eigen::VectorXf gc = g.col(c);
      lhs += Eigen::SparseMatrix<float>(gc.asDiagonal() * dtd * gc.asDiagonal());
      rhs -= gc.asDiagonal() * (dtd * a.col(c));
    }
    solver.compute(lhs);
    const Eigen::VectorXf delta = solver.solve(rhs);
    for (int f = 0; f < n; ++f) h[f] = std::min(h[f] + delta(f), limit[f]);
  }
  return h;
}

}  // namespace motion_internal
}  // namespace smd
