#include "core/body/smpl_import.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/body/internal/import_util.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

absl::Status Invalid(absl::string_view source, absl::string_view array, absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat(source, ": array '", array, "' ", what));
}

std::string ShapeString(const std::vector<int64_t>& shape) {
  return absl::StrCat("[", absl::StrJoin(shape, ", "), "]");
}

// The array `name` with `rank` dimensions; dims[i] >= 0 must match exactly, -1 is free.
absl::StatusOr<const NpyArray*> Get(const NpzArrays& arrays, absl::string_view source,
                                    const std::string& name, const std::vector<int64_t>& dims) {
  auto it = arrays.find(name);
  if (it == arrays.end()) {
    std::vector<std::string> present;
    for (const auto& [k, v] : arrays) present.push_back(k);
    return Invalid(source, name, absl::StrCat("is missing (the file has: ",
                                              absl::StrJoin(present, ", "), ")"));
  }
  const NpyArray& a = it->second;
  bool ok = a.ndim() == static_cast<int>(dims.size());
  for (size_t i = 0; ok && i < dims.size(); ++i) ok = dims[i] < 0 || a.shape[i] == dims[i];
  if (!ok) {
    std::vector<std::string> want;
    for (int64_t d : dims) want.push_back(d < 0 ? "*" : absl::StrCat(d));
    return Invalid(source, name, absl::StrCat("has shape ", ShapeString(a.shape), ", expected [",
                                              absl::StrJoin(want, ", "), "]"));
  }
  if (a.dtype == NpyDtype::kBool) return Invalid(source, name, "is boolean, expected numbers");
  return &a;
}

bool IsInteger(const NpyArray& a) {
  return a.dtype == NpyDtype::kInt32 || a.dtype == NpyDtype::kInt64 ||
         a.dtype == NpyDtype::kUInt32 || a.dtype == NpyDtype::kUInt8;
}

absl::Status CheckFinite(const std::vector<float>& v, absl::string_view source,
                         absl::string_view name) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      return Invalid(source, name, absl::StrCat("has a non-finite value at flat index ", i));
    }
  }
  return absl::OkStatus();
}

// The first `keep` of S columns of a C-order [N, 3, S] array as [N * 3, keep].
Eigen::MatrixXf FlattenDirs(const std::vector<float>& v, int64_t n3, int64_t s, int64_t keep) {
  Eigen::MatrixXf m(n3, keep);
  for (int64_t r = 0; r < n3; ++r) {
    for (int64_t c = 0; c < keep; ++c) m(r, c) = v[r * s + c];
  }
  return m;
}

const char* const kBodyJoints[22] = {
    "pelvis",     "left_hip",       "right_hip",      "spine1",      "left_knee",
    "right_knee", "spine2",         "left_ankle",     "right_ankle", "spine3",
    "left_foot",  "right_foot",     "neck",           "left_collar", "right_collar",
    "head",       "left_shoulder",  "right_shoulder", "left_elbow",  "right_elbow",
    "left_wrist", "right_wrist"};

// 15 finger joints per hand in MANO's order (index, middle, pinky, ring, thumb; 1 = base).
void AppendHand(const std::string& side, std::vector<std::string>* names) {
  for (const char* finger : {"index", "middle", "pinky", "ring", "thumb"}) {
    for (int k = 1; k <= 3; ++k) names->push_back(absl::StrCat(side, "_", finger, k));
  }
}

}  // namespace

SmplFamily SmplFamilyFromJointCount(int num_joints) {
  switch (num_joints) {
    case 24: return SmplFamily::kSmpl;
    case 52: return SmplFamily::kSmplH;
    case 55: return SmplFamily::kSmplX;
    default: return SmplFamily::kUnknown;
  }
}

std::vector<std::string> SmplJointNames(SmplFamily family) {
  if (family == SmplFamily::kUnknown) return {};
  std::vector<std::string> names(std::begin(kBodyJoints), std::end(kBodyJoints));
  switch (family) {
    case SmplFamily::kSmpl:
      names.push_back("left_hand");
      names.push_back("right_hand");
      break;
    case SmplFamily::kSmplH:
      AppendHand("left", &names);
      AppendHand("right", &names);
      break;
    case SmplFamily::kSmplX:
      names.push_back("jaw");
      names.push_back("left_eye");
      names.push_back("right_eye");
      AppendHand("left", &names);
      AppendHand("right", &names);
      break;
    case SmplFamily::kUnknown:
      break;
  }
  return names;
}

absl::StatusOr<BodyModel> ImportSmplArrays(const NpzArrays& arrays, absl::string_view source,
                                           const SmplImportOptions& options) {
  SMD_ASSIGN_OR_RETURN(const NpyArray* v_template, Get(arrays, source, "v_template", {-1, 3}));
  const int64_t n = v_template->shape[0];
  if (n == 0) return Invalid(source, "v_template", "has no vertices");
  SMD_ASSIGN_OR_RETURN(const NpyArray* kintree, Get(arrays, source, "kintree_table", {2, -1}));
  const int64_t j = kintree->shape[1];
  if (j == 0) return Invalid(source, "kintree_table", "has no joints");
  if (!IsInteger(*kintree)) return Invalid(source, "kintree_table", "is not an integer array");
  SMD_ASSIGN_OR_RETURN(const NpyArray* shapedirs, Get(arrays, source, "shapedirs", {n, 3, -1}));
  SMD_ASSIGN_OR_RETURN(const NpyArray* j_regressor, Get(arrays, source, "J_regressor", {j, n}));
  SMD_ASSIGN_OR_RETURN(const NpyArray* weights, Get(arrays, source, "weights", {n, j}));
  SMD_ASSIGN_OR_RETURN(const NpyArray* faces, Get(arrays, source, "f", {-1, 3}));
  if (!IsInteger(*faces)) return Invalid(source, "f", "is not an integer array");
  const NpyArray* posedirs = nullptr;
  if (options.pose_correctives && arrays.count("posedirs") > 0) {
    SMD_ASSIGN_OR_RETURN(posedirs, Get(arrays, source, "posedirs", {n, 3, 9 * (j - 1)}));
  }

  const SmplFamily family = SmplFamilyFromJointCount(static_cast<int>(j));
  const int64_t s_all = shapedirs->shape[2];
  int64_t keep = s_all;
  if (options.num_betas >= 0) {
    if (options.num_betas > s_all) {
      return Invalid(source, "shapedirs",
                     absl::StrCat("has ", s_all, " shape columns, fewer than num_betas = ",
                                  options.num_betas));
    }
    keep = options.num_betas;
  } else if (family == SmplFamily::kSmplX) {
    if (s_all == 400) keep = 300;
    if (s_all == 20) keep = 10;
  }

  BodyModel model;
  // Vertices and faces.
  const std::vector<float> v = v_template->ToFloat();
  SMD_RETURN_IF_ERROR(CheckFinite(v, source, "v_template"));
  model.v_template.resize(n, 3);
  for (int64_t i = 0; i < n * 3; ++i) model.v_template.data()[i] = v[i];
  const std::vector<int64_t> f = faces->ToInt64();
  model.faces.resize(faces->shape[0], 3);
  for (size_t i = 0; i < f.size(); ++i) {
    if (f[i] < 0 || f[i] >= n) {
      return Invalid(source, "f", absl::StrCat("face ", i / 3, " has vertex index ", f[i],
                                               " outside [0, ", n, ")"));
    }
    model.faces.data()[i] = static_cast<int32_t>(f[i]);
  }

  // Blend shapes: C-order [N, 3, S] is already row 3 v + axis, column s.
  const std::vector<float> sd = shapedirs->ToFloat();
  SMD_RETURN_IF_ERROR(CheckFinite(sd, source, "shapedirs"));
  model.shapedirs = FlattenDirs(sd, n * 3, s_all, keep);
  if (posedirs != nullptr) {
    const std::vector<float> pd = posedirs->ToFloat();
    SMD_RETURN_IF_ERROR(CheckFinite(pd, source, "posedirs"));
    const int64_t p = 9 * (j - 1);
    model.posedirs = FlattenDirs(pd, n * 3, p, p);
  } else {
    model.posedirs.resize(n * 3, 0);
  }

  // Regressor: dense in the file, mostly zeros (SMPL: ~8% non-zero).
  const std::vector<float> jr = j_regressor->ToFloat();
  SMD_RETURN_IF_ERROR(CheckFinite(jr, source, "J_regressor"));
  std::vector<Eigen::Triplet<float>> triplets;
  for (int64_t r = 0; r < j; ++r) {
    for (int64_t c = 0; c < n; ++c) {
      const float w = jr[r * n + c];
      if (w != 0.0f) triplets.emplace_back(static_cast<int>(r), static_cast<int>(c), w);
    }
  }
  model.j_regressor.resize(j, n);
  model.j_regressor.setFromTriplets(triplets.begin(), triplets.end());

  const std::vector<float> w = weights->ToFloat();
  SMD_RETURN_IF_ERROR(CheckFinite(w, source, "weights"));
  model.weights.resize(n, j);
  for (int64_t r = 0; r < n; ++r) {
    for (int64_t c = 0; c < j; ++c) model.weights(r, c) = w[r * j + c];
  }

  // Kinematic tree: row 0 parents, row 1 ids. The root's parent is a sentinel (uint32
  // 4294967295 in SMPL's files, -1 in some conversions): anything out of range.
  const std::vector<int64_t> kt = kintree->ToInt64();
  model.parents.resize(j);
  for (int64_t c = 0; c < j; ++c) {
    if (kt[j + c] != c) {
      return Invalid(source, "kintree_table",
                     absl::StrCat("row 1 (joint ids) has ", kt[j + c], " at column ", c,
                                  "; expected the identity 0..J-1"));
    }
    const int64_t parent = kt[c];
    if (c == 0) {
      if (parent >= 0 && parent < j) {
        return Invalid(source, "kintree_table",
                       absl::StrCat("root joint 0 has parent ", parent, "; expected a sentinel"));
      }
      model.parents[0] = -1;
    } else {
      if (parent < 0 || parent >= c) {
        return Invalid(source, "kintree_table",
                       absl::StrCat("joint ", c, " has parent ", parent,
                                    "; parents must precede their children"));
      }
      model.parents[c] = static_cast<int>(parent);
    }
  }

  model.joint_names = SmplJointNames(family);
  if (model.joint_names.empty()) {
    for (int64_t c = 0; c < j; ++c) model.joint_names.push_back(absl::StrCat("joint", c));
  } else {
    model.joint_mirror = internal::MirrorJointsByName(model.joint_names, {{"left_", "right_"}});
  }
  model.vertex_mirror =
      internal::MirrorVerticesByReflection(model.v_template, options.mirror_tolerance);

  for (int64_t c = 0; c < keep; ++c) {
    ShapeComponent sc;
    sc.name = absl::StrCat("beta", c);
    sc.description = absl::StrCat("SMPL shape coefficient ", c,
                                  " (principal component of registered scans, unit std)");
    // Betas are in units of the training population's standard deviation; +-3 covers
    // nearly all real bodies.
    sc.min_value = -3.0f;
    sc.max_value = 3.0f;
    model.shape_components.push_back(std::move(sc));
  }

  uint64_t hash = internal::Fnv1a64(absl::StrCat(n, ",", j, ",", keep));
  for (const NpyArray* a : {v_template, shapedirs, j_regressor, weights, kintree, faces}) {
    hash = internal::Fnv1a64(a->data, hash);
  }
  if (posedirs != nullptr) hash = internal::Fnv1a64(posedirs->data, hash);
  const char* prefix = family == SmplFamily::kSmpl    ? "smpl"
                       : family == SmplFamily::kSmplH ? "smplh"
                       : family == SmplFamily::kSmplX ? "smplx"
                                                      : "smpl-like";
  model.id = absl::StrCat(prefix, "-", internal::HashHex(hash));
  return model;
}

absl::StatusOr<BodyModel> ImportSmplNpz(const std::string& path,
                                        const SmplImportOptions& options) {
  SMD_ASSIGN_OR_RETURN(NpzArrays arrays, ReadNpz(path));
  return ImportSmplArrays(arrays, path, options);
}

}  // namespace smd
