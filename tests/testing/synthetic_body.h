// A small, seeded, synthetic BodyModel for the body tests: an icosphere "torso" with a
// five-joint tree (a root, a spine, two arms, one forearm), random shape and pose
// directions, Gaussian-falloff skinning weights and a nearest-vertices joint regressor.
//
//   BodyModel body = smd::testing::MakeSyntheticBody();   // 162 vertices, 5 joints, S = 4
//
// It satisfies ValidateBodyModel; it is not meant to look like anything.
#ifndef SMD_TESTS_TESTING_SYNTHETIC_BODY_H_
#define SMD_TESTS_TESTING_SYNTHETIC_BODY_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "core/body/body_model.h"
#include "core/geometry/primitives.h"

namespace smd::testing {

struct SyntheticBodyOptions {
  int subdivisions = 2;          // icosphere level: 162 vertices
  int num_shape_components = 4;
  bool pose_correctives = true;
  bool mirrors = true;
  uint32_t seed = 7;
};

inline BodyModel MakeSyntheticBody(const SyntheticBodyOptions& options = {}) {
  BodyModel body;
  body.id = "synthetic-test-body";
  const Mesh sphere = MakeIcosphere(options.subdivisions, /*radius=*/0.5f);
  body.v_template = sphere.vertices;
  body.faces = sphere.faces;
  const int n = body.num_vertices();

  // Joint rest positions (metres) inside the sphere, each mirrored pair at +-x.
  const std::vector<Eigen::Vector3f> joint_targets = {
      {0.0f, -0.2f, 0.0f}, {0.0f, 0.1f, 0.0f}, {0.25f, 0.2f, 0.0f},
      {-0.25f, 0.2f, 0.0f}, {0.4f, 0.25f, 0.05f}};
  body.parents = {-1, 0, 1, 1, 2};
  body.joint_names = {"root", "spine", "left_arm", "right_arm", "left_forearm"};
  const int j = body.num_joints();

  // Regressor: the average of the 6 vertices nearest to a point pulled 30% outward from
  // the target, so the regressed joints are distinct and inside the hull.
  std::vector<Eigen::Triplet<float>> triplets;
  for (int k = 0; k < j; ++k) {
    const Eigen::Vector3f target = joint_targets[k] * 1.3f;
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + 6, order.end(), [&](int a, int b) {
      return (body.v_template.row(a).transpose() - target).squaredNorm() <
             (body.v_template.row(b).transpose() - target).squaredNorm();
    });
    std::sort(order.begin(), order.begin() + 6);
    for (int i = 0; i < 6; ++i) triplets.emplace_back(k, order[i], 1.0f / 6.0f);
  }
  body.j_regressor.resize(j, n);
  body.j_regressor.setFromTriplets(triplets.begin(), triplets.end());
  body.j_regressor.makeCompressed();

  // Weights: Gaussian falloff from each joint target (sigma 0.2 m), normalised in double.
  body.weights.resize(n, j);
  for (int v = 0; v < n; ++v) {
    std::vector<double> w(j);
    double sum = 0.0;
    for (int k = 0; k < j; ++k) {
      const double d2 = (body.v_template.row(v).transpose() - joint_targets[k]).squaredNorm();
      w[k] = std::exp(-d2 / (0.2 * 0.2)) + 1e-3;
      sum += w[k];
    }
    for (int k = 0; k < j; ++k) body.weights(v, k) = static_cast<float>(w[k] / sum);
  }

  std::mt19937 rng(options.seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  body.shapedirs.resize(3 * n, options.num_shape_components);
  for (int i = 0; i < body.shapedirs.size(); ++i) body.shapedirs.data()[i] = 0.02f * normal(rng);
  if (options.pose_correctives) {
    body.posedirs.resize(3 * n, 9 * (j - 1));
    for (int i = 0; i < body.posedirs.size(); ++i) body.posedirs.data()[i] = 0.005f * normal(rng);
  }
  for (int s = 0; s < options.num_shape_components; ++s) {
    body.shape_components.push_back(
        {"c" + std::to_string(s), "synthetic component " + std::to_string(s), -2.0f, 2.0f});
  }

  if (options.mirrors) {
    // The icosphere is symmetric under x -> -x: pair each vertex with its reflection.
    body.vertex_mirror.resize(n);
    for (int v = 0; v < n; ++v) {
      Eigen::Vector3f reflected = body.v_template.row(v).transpose();
      reflected.x() = -reflected.x();
      int best = 0;
      for (int u = 1; u < n; ++u) {
        if ((body.v_template.row(u).transpose() - reflected).squaredNorm() <
            (body.v_template.row(best).transpose() - reflected).squaredNorm()) {
          best = u;
        }
      }
      body.vertex_mirror[v] = best;
    }
    body.joint_mirror = {0, 1, 3, 2, 4};
  }
  return body;
}

}  // namespace smd::testing

#endif  // SMD_TESTS_TESTING_SYNTHETIC_BODY_H_
