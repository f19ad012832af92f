#include "core/body/body_model.h"

#include <cmath>
#include <random>
#include <set>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace smd {
namespace {

// Weight and regressor rows are stored in float32; 1e-4 is ~1000 ulps at 1.0, loose enough
// for sums of a few dozen float terms and tight enough to catch a missing normalisation.
constexpr double kRowSumTolerance = 1e-4;

absl::Status Invalid(absl::string_view message) {
  return absl::InvalidArgumentError(absl::StrCat("body model: ", message));
}

template <typename Matrix>
absl::Status CheckFinite(const Matrix& m, absl::string_view field) {
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (!std::isfinite(static_cast<double>(m(r, c)))) {
        return Invalid(absl::StrCat(field, " (", r, ", ", c, ") is not finite"));
      }
    }
  }
  return absl::OkStatus();
}

// `map` is empty, or [size] with every entry in range and map[map[i]] == i.
absl::Status CheckMirror(const std::vector<int>& map, int size, absl::string_view field) {
  if (map.empty()) return absl::OkStatus();
  if (static_cast<int>(map.size()) != size) {
    return Invalid(absl::StrCat(field, " has ", map.size(), " entries, expected ", size,
                                " (or none)"));
  }
  for (int i = 0; i < size; ++i) {
    if (map[i] < 0 || map[i] >= size) {
      return Invalid(absl::StrCat(field, "[", i, "] = ", map[i], " is out of range [0, ", size,
                                  ")"));
    }
  }
  for (int i = 0; i < size; ++i) {
    if (map[map[i]] != i) {
      return Invalid(absl::StrCat(field, " is not an involution: ", field, "[", i, "] = ",
                                  map[i], " but ", field, "[", map[i], "] = ", map[map[i]]));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckShapeComponents(const BodyModel& model) {
  const int s = model.num_shape_components();
  if (static_cast<int>(model.shape_components.size()) != s) {
    return Invalid(absl::StrCat("shape_components has ", model.shape_components.size(),
                                " entries but shapedirs has ", s, " columns"));
  }
  std::set<std::string> names;
  for (int i = 0; i < s; ++i) {
    const ShapeComponent& c = model.shape_components[i];
    if (c.name.empty()) return Invalid(absl::StrCat("shape_components[", i, "] has no name"));
    if (!names.insert(c.name).second) {
      return Invalid(absl::StrCat("shape_components[", i, "] repeats the name '", c.name, "'"));
    }
    if (!std::isfinite(c.min_value) || !std::isfinite(c.max_value) ||
        c.min_value > c.max_value) {
      return Invalid(absl::StrCat("shape_components[", i, "] ('", c.name, "') has range [",
                                  c.min_value, ", ", c.max_value,
                                  "]; expected finite min <= max"));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckWeights(const BodyModel& model) {
  const int n = model.num_vertices(), j = model.num_joints();
  if (model.weights.rows() != n || model.weights.cols() != j) {
    return Invalid(absl::StrCat("weights is [", model.weights.rows(), ", ",
                                model.weights.cols(), "], expected [N = ", n, ", J = ", j,
                                "]"));
  }
  if (absl::Status s = CheckFinite(model.weights, "weights"); !s.ok()) return s;
  for (int v = 0; v < n; ++v) {
    double sum = 0.0;
    for (int k = 0; k < j; ++k) {
      const float w = model.weights(v, k);
      if (w < 0.0f) {
        return Invalid(absl::StrCat("weights row ", v, " has a negative weight ", w,
                                    " for joint ", k));
      }
      sum += w;
    }
    if (std::abs(sum - 1.0) > kRowSumTolerance) {
      return Invalid(absl::StrFormat("weights row %d sums to %.6g (must be 1 within %g)", v,
                                     sum, kRowSumTolerance));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckRegressor(const BodyModel& model) {
  const int n = model.num_vertices(), j = model.num_joints();
  const auto& reg = model.j_regressor;
  if (reg.rows() != j || reg.cols() != n) {
    return Invalid(absl::StrCat("j_regressor is [", reg.rows(), ", ", reg.cols(),
                                "], expected [J = ", j, ", N = ", n, "]"));
  }
  for (int r = 0; r < reg.outerSize(); ++r) {
    double sum = 0.0;
    for (Eigen::SparseMatrix<float, Eigen::RowMajor>::InnerIterator it(reg, r); it; ++it) {
      if (!std::isfinite(it.value())) {
        return Invalid(absl::StrCat("j_regressor (", r, ", ", it.col(), ") is not finite"));
      }
      sum += it.value();
    }
    if (std::abs(sum - 1.0) > kRowSumTolerance) {
      return Invalid(absl::StrFormat("j_regressor row %d sums to %.6g (must be 1 within %g)", r,
                                     sum, kRowSumTolerance));
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidateBodyModel(const BodyModel& model) {
  const int n = model.num_vertices();
  const int j = model.num_joints();
  if (n == 0) return Invalid("v_template is empty (no vertices)");
  if (model.faces.rows() == 0) return Invalid("faces is empty");
  if (j == 0) return Invalid("parents is empty (no joints)");
  if (absl::Status s = CheckFinite(model.v_template, "v_template"); !s.ok()) return s;
  for (int f = 0; f < model.faces.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int32_t i = model.faces(f, c);
      if (i < 0 || i >= n) {
        return Invalid(absl::StrCat("faces row ", f, " index ", i, " is out of range [0, ", n,
                                    ")"));
      }
    }
    if (model.faces(f, 0) == model.faces(f, 1) || model.faces(f, 1) == model.faces(f, 2) ||
        model.faces(f, 0) == model.faces(f, 2)) {
      return Invalid(absl::StrCat("faces row ", f, " repeats a vertex"));
    }
  }

  if (model.parents[0] != -1) {
    return Invalid(absl::StrCat("parents[0] = ", model.parents[0], ", expected -1 (the root)"));
  }
  for (int k = 1; k < j; ++k) {
    if (model.parents[k] < 0 || model.parents[k] >= k) {
      return Invalid(absl::StrCat("parents[", k, "] = ", model.parents[k],
                                  " is not topologically ordered (need 0 <= parent < ", k,
                                  ")"));
    }
  }
  if (static_cast<int>(model.joint_names.size()) != j) {
    return Invalid(absl::StrCat("joint_names has ", model.joint_names.size(),
                                " entries, expected J = ", j));
  }

  if (model.shapedirs.rows() != 3 * n) {
    return Invalid(absl::StrCat("shapedirs has ", model.shapedirs.rows(),
                                " rows, expected 3 * N = ", 3 * n));
  }
  if (absl::Status s = CheckFinite(model.shapedirs, "shapedirs"); !s.ok()) return s;
  if (absl::Status s = CheckShapeComponents(model); !s.ok()) return s;

  if (model.has_pose_correctives()) {
    if (model.posedirs.rows() != 3 * n || model.posedirs.cols() != 9 * (j - 1)) {
      return Invalid(absl::StrCat("posedirs is [", model.posedirs.rows(), ", ",
                                  model.posedirs.cols(), "], expected [3 * N = ", 3 * n,
                                  ", 9 * (J - 1) = ", 9 * (j - 1), "] or no columns"));
    }
    if (absl::Status s = CheckFinite(model.posedirs, "posedirs"); !s.ok()) return s;
  }

  if (absl::Status s = CheckRegressor(model); !s.ok()) return s;
  if (absl::Status s = CheckWeights(model); !s.ok()) return s;
  if (absl::Status s = CheckMirror(model.vertex_mirror, n, "vertex_mirror"); !s.ok()) return s;
  if (absl::Status s = CheckMirror(model.joint_mirror, j, "joint_mirror"); !s.ok()) return s;
  return absl::OkStatus();
}

Eigen::VectorXf RandomShape(const BodyModel& model, uint32_t seed) {
  std::mt19937 rng(seed);
  Eigen::VectorXf beta(model.num_shape_components());
  for (int i = 0; i < beta.size(); ++i) {
    const ShapeComponent& c = model.shape_components[i];
    const float u = static_cast<float>(rng() >> 8) * (1.0f / 16777216.0f);
    beta(i) = c.min_value + u * (c.max_value - c.min_value);
  }
  return beta;
}

}  // namespace smd
