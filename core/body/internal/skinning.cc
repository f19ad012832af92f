#include "core/body/internal/skinning.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "absl/strings/str_cat.h"
#include "core/body/internal/procedural_skeleton.h"
#include "core/body/internal/symmetric_mesh.h"

namespace smd {
namespace body_internal {
namespace {

using Eigen::Vector3d;

// Softmax temperature (metres of part-field difference per factor e): blends two
// bones over ~3-4 cm around a joint before diffusion.
constexpr double kTemperature = 0.012;
constexpr int kDiffusionSteps = 6;
constexpr double kPrune = 1e-3;

// Row `row` of `w` with left and right joints swapped.
Eigen::RowVectorXd MirrorJoints(const Eigen::RowVectorXd& row) {
  Eigen::RowVectorXd out(row.size());
  for (int j = 0; j < kNumJoints; ++j) out[JointMirror()[j]] = row[j];
  return out;
}

void MirrorRows(const BodyMesh& mesh, Eigen::MatrixXd* w) {
  for (size_t v = 0; v < mesh.mirror.size(); ++v) {
    const int m = mesh.mirror[v];
    if (m == static_cast<int>(v)) {
      const Eigen::RowVectorXd row = w->row(v);
      w->row(v) = 0.5 * (row + MirrorJoints(row));  // a + b == b + a: exactly symmetric
    } else if (mesh.canonical[v]) {
      w->row(m) = MirrorJoints(w->row(v));
    }
  }
}

// Search radius (metres) for each joint's regressor vertices: about twice the flesh's
// radius there, so that the vertices surround the joint on every side.
double RegressorRadius(int joint) {
  switch (joint) {
    case kPelvis: case kSpine1: case kSpine2: case kSpine3: return 0.19;
    case kLeftHip: case kRightHip: return 0.13;
    case kLeftKnee: case kRightKnee: return 0.09;
    case kLeftAnkle: case kRightAnkle: return 0.075;
    case kLeftFoot: case kRightFoot: return 0.06;
    case kNeck: return 0.085;
    case kLeftCollar: case kRightCollar: return 0.12;
    case kHead: return 0.12;
    case kLeftShoulder: case kRightShoulder: return 0.09;
    case kLeftElbow: case kRightElbow: return 0.07;
    case kLeftWrist: case kRightWrist: return 0.05;
    default: return 0.045;  // hands
  }
}

// Maximum-entropy weights: w_i proportional to prior_i * exp(lambda . d_i), with lambda
// found by Newton's method so that sum w_i d_i = 0 (d_i = p_i - joint). The problem is
// convex and solvable exactly when the joint lies inside the points' convex hull.
bool MaxEntropyWeights(const std::vector<Vector3d>& d, const std::vector<double>& prior,
                       std::vector<double>* w) {
  const size_t n = d.size();
  w->assign(n, 0.0);
  if (n < 4) return false;
  Vector3d lambda = Vector3d::Zero();
  auto objective = [&](const Vector3d& l, std::vector<double>* weights) {
    double top = -1e300;
    for (size_t i = 0; i < n; ++i) top = std::max(top, l.dot(d[i]));
    double sum = 0;
    for (size_t i = 0; i < n; ++i) {
      (*weights)[i] = prior[i] * std::exp(l.dot(d[i]) - top);
      sum += (*weights)[i];
    }
    for (double& x : *weights) x /= sum;
    return std::log(sum) + top;
  };
  std::vector<double> trial(n);
  double f = objective(lambda, w);
  for (int it = 0; it < 200; ++it) {
    Vector3d g = Vector3d::Zero();
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < n; ++i) {
      g += (*w)[i] * d[i];
      h += (*w)[i] * d[i] * d[i].transpose();
    }
    h -= g * g.transpose();
    if (g.norm() < 1e-10) return true;
    const Vector3d step = -(h + 1e-14 * Eigen::Matrix3d::Identity()).ldlt().solve(g);
    double t = 1.0;
    while (t > 1e-12) {
      const double f_trial = objective(lambda + t * step, &trial);
      if (f_trial <= f + 1e-4 * t * g.dot(step)) {
        lambda += t * step;
        f = f_trial;
        w->swap(trial);
        break;
      }
      t *= 0.5;
    }
    if (t <= 1e-12) break;
  }
  Vector3d g = Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) g += (*w)[i] * d[i];
  return g.norm() < 1e-8;
}

}  // namespace

Eigen::MatrixXd ComputeSkinningWeights(const BodySdf& sdf, const BodyMesh& mesh) {
  const int n = static_cast<int>(mesh.positions.size());
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, kNumJoints);
  for (int v = 0; v < n; ++v) {
    if (!mesh.canonical[v]) continue;
    const std::array<double, kNumJoints> part = sdf.PartFields(mesh.positions[v]);
    const double nearest = *std::min_element(part.begin(), part.end());
    for (int j = 0; j < kNumJoints; ++j) {
      const double excess = (part[j] - nearest) / kTemperature;
      if (excess < 8.0) w(v, j) = std::exp(-excess);  // beyond e^-8: a far part, none
    }
    w.row(v) /= w.row(v).sum();
  }
  MirrorRows(mesh, &w);
  const std::vector<std::vector<int>> ring = VertexNeighbors(mesh.faces, n);
  for (int step = 0; step < kDiffusionSteps; ++step) {
    Eigen::MatrixXd next = w;
    for (int v = 0; v < n; ++v) {
      if (!mesh.canonical[v] || ring[v].empty()) continue;
      Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(kNumJoints);
      for (int u : ring[v]) mean += w.row(u);
      next.row(v) = 0.5 * w.row(v) + (0.5 / static_cast<double>(ring[v].size())) * mean;
    }
    w = std::move(next);
    MirrorRows(mesh, &w);
  }
  for (int v = 0; v < n; ++v) {
    if (!mesh.canonical[v]) continue;
    for (int j = 0; j < kNumJoints; ++j) {
      if (w(v, j) < kPrune) w(v, j) = 0.0;
    }
    w.row(v) /= w.row(v).sum();
  }
  MirrorRows(mesh, &w);
  return w;
}

absl::StatusOr<Eigen::SparseMatrix<double, Eigen::RowMajor>> ComputeJointRegressor(
    const BodyMesh& mesh, const Eigen::MatrixXd& weights,
    const std::vector<Vector3d>& joints) {
  const int n = static_cast<int>(mesh.positions.size());
  const std::vector<int>& parents = JointParents();
  std::vector<Eigen::Triplet<double>> triplets;
  std::vector<std::vector<std::pair<int, double>>> rows(kNumJoints);
  for (int j = 0; j < kNumJoints; ++j) {
    const int mj = JointMirror()[j];
    if (joints[j].x() < 0) continue;  // right joints: mirrored from the left below
    // The joint's neighbourhood: its own bone, its parent's and its children's.
    std::vector<int> family = {j};
    if (parents[j] >= 0) family.push_back(parents[j]);
    for (int c = 0; c < kNumJoints; ++c) {
      if (parents[c] == j) family.push_back(c);
    }
    bool solved = false;
    for (double radius = RegressorRadius(j); !solved && radius < 0.5; radius *= 1.25) {
      std::vector<int> ids;
      std::vector<Vector3d> d;
      std::vector<double> prior;
      for (int v = 0; v < n; ++v) {
        const Vector3d dv = mesh.positions[v] - joints[j];
        const double r2 = dv.squaredNorm() / (radius * radius);
        if (r2 >= 1.0) continue;
        double own = 0;
        for (int f : family) own += weights(v, f);
        if (own < 0.3) continue;  // a neighbouring limb's surface, not this joint's
        ids.push_back(v);
        d.push_back(dv);
        prior.push_back((1 - r2) * (1 - r2));
      }
      std::vector<double> w;
      if (!MaxEntropyWeights(d, prior, &w)) continue;
      solved = true;
      std::vector<double> dense(static_cast<size_t>(n), 0.0);
      for (size_t i = 0; i < ids.size(); ++i) dense[ids[i]] = w[i];
      if (mj == j) {  // central joint: average with the mirror image (still exact)
        std::vector<double> sym(dense.size());
        for (int v = 0; v < n; ++v) sym[v] = 0.5 * (dense[v] + dense[mesh.mirror[v]]);
        dense.swap(sym);
      }
      for (int v = 0; v < n; ++v) {
        if (dense[v] > 0) rows[j].push_back({v, dense[v]});
      }
      if (mj != j) {
        for (const auto& [v, value] : rows[j]) rows[mj].push_back({mesh.mirror[v], value});
        std::sort(rows[mj].begin(), rows[mj].end());
      }
    }
    if (!solved) {
      return absl::InternalError(
          absl::StrCat("procedural body: no vertex ring encloses joint ", JointNames()[j]));
    }
  }
  for (int j = 0; j < kNumJoints; ++j) {
    for (const auto& [v, value] : rows[j]) triplets.emplace_back(j, v, value);
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> regressor(kNumJoints, n);
  regressor.setFromTriplets(triplets.begin(), triplets.end());
  return regressor;
}

}  // namespace body_internal
}  // namespace smd
