#include "core/body/makehuman_import.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/body/internal/import_util.h"
#include "core/geometry/obj_io.h"
#include "core/geometry/submesh.h"
#include "core/geometry/vertex_groups.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

constexpr double kDecimetresToMetres = 0.1;  // MakeHuman's unit is the decimetre

using Json = nlohmann::ordered_json;  // keeps the rig's bone order

absl::StatusOr<Json> ReadJson(const std::string& path) {
  SMD_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return absl::InvalidArgumentError(absl::StrCat(path, ": malformed JSON"));
  return j;
}

// ---- Targets ----------------------------------------------------------------------------

// A target as dense offsets [3 * tracked] over the tracked vertices, decimetres.
using Offsets = Eigen::VectorXf;

absl::StatusOr<std::string> ReadGzip(const std::string& path) {
  if (!std::filesystem::exists(path)) return absl::NotFoundError(absl::StrCat(path, ": not found"));
  gzFile f = gzopen(path.c_str(), "rb");
  if (f == nullptr) return absl::InternalError(absl::StrCat(path, ": cannot open"));
  std::string out;
  char buf[1 << 16];
  int n;
  while ((n = gzread(f, buf, sizeof buf)) > 0) out.append(buf, n);
  int err = 0;
  const char* msg = gzerror(f, &err);
  const std::string message = msg != nullptr ? msg : "";
  gzclose(f);
  if (n < 0 || (err != Z_OK && err != Z_STREAM_END)) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": corrupt gzip (", message, ")"));
  }
  return out;
}

class TargetCache {
 public:
  // `tracked_of_base[v]` is the tracked row of base vertex v, or -1.
  TargetCache(std::string dir, std::vector<int> tracked_of_base, int num_tracked)
      : dir_(std::move(dir)), tracked_of_base_(std::move(tracked_of_base)),
        num_tracked_(num_tracked) {}

  // Target "<relative>.target.gz" under targets/macrodetails. An empty file is a zero
  // target (MakeHuman ships the average levels as empty files).
  absl::StatusOr<const Offsets*> Get(const std::string& relative) {
    auto it = cache_.find(relative);
    if (it != cache_.end()) return it->second.get();
    const std::string path = absl::StrCat(dir_, "/", relative, ".target.gz");
    SMD_ASSIGN_OR_RETURN(std::string text, ReadGzip(path));
    auto offsets = std::make_unique<Offsets>(Offsets::Zero(3 * num_tracked_));
    const char* p = text.c_str();
    int line = 0;
    while (*p != '\0') {
      ++line;
      const char* end = std::strchr(p, '\n');
      if (end == nullptr) end = p + std::strlen(p);
      while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
      if (p < end && *p != '#') {
        char* q;
        const long v = std::strtol(p, &q, 10);
        float d[3];
        bool ok = q != p;
        for (int a = 0; a < 3 && ok; ++a) {
          const char* s = q;
          d[a] = std::strtof(s, &q);
          ok = q != s && std::isfinite(d[a]);
        }
        if (!ok || q > end || v < 0 || v >= static_cast<long>(tracked_of_base_.size())) {
          return absl::InvalidArgumentError(absl::StrCat(
              path, ":", line, ": expected 'vertex dx dy dz' with a base-mesh vertex index"));
        }
        const int row = tracked_of_base_[v];
        if (row >= 0) {
          for (int a = 0; a < 3; ++a) (*offsets)[3 * row + a] = d[a];
        }
      }
      p = *end == '\0' ? end : end + 1;
    }
    const Offsets* result = offsets.get();
    cache_[relative] = std::move(offsets);
    return result;
  }

 private:
  std::string dir_;
  std::vector<int> tracked_of_base_;
  int num_tracked_;
  std::map<std::string, std::unique_ptr<Offsets>> cache_;
};

// Macro slider values, each in [0, 1] (race shares sum to 1).
struct Macro {
  double gender, age, muscle, weight, height, proportions;
  double race[3];  // african, asian, caucasian
};
constexpr int kNumMacroParams = 9;
const char* const kMacroParamNames[kNumMacroParams] = {
    "gender (male +)", "age", "muscle", "weight", "height", "ideal proportions",
    "african share", "asian share", "caucasian share"};
double MacroParam(const Macro& m, int i) {
  const double v[kNumMacroParams] = {m.gender, m.age, m.muscle, m.weight, m.height,
                                     m.proportions, m.race[0], m.race[1], m.race[2]};
  return v[i];
}

using Levels = std::vector<std::pair<std::string, double>>;  // level name, weight > 0

void AddLevel(Levels* levels, const char* name, double w) {
  if (w > 1e-9) levels->emplace_back(name, w);
}

Levels AgeLevels(double v) {
  Levels l;
  if (v < 0.1875) {
    AddLevel(&l, "baby", 1 - v / 0.1875);
    AddLevel(&l, "child", v / 0.1875);
  } else if (v < 0.5) {
    AddLevel(&l, "child", 1 - (v - 0.1875) / 0.3125);
    AddLevel(&l, "young", (v - 0.1875) / 0.3125);
  } else {
    AddLevel(&l, "young", 1 - (v - 0.5) / 0.5);
    AddLevel(&l, "old", (v - 0.5) / 0.5);
  }
  return l;
}

// min/average/max with knots 0, 0.5, 1 (muscle, weight).
Levels ThreeLevels(double v, const char* stem) {
  Levels l;
  const std::string mn = absl::StrCat("min", stem), av = absl::StrCat("average", stem),
                    mx = absl::StrCat("max", stem);
  if (v < 0.5) {
    AddLevel(&l, mn.c_str(), 1 - 2 * v);
    AddLevel(&l, av.c_str(), 2 * v);
  } else {
    AddLevel(&l, av.c_str(), 2 - 2 * v);
    AddLevel(&l, mx.c_str(), 2 * v - 1);
  }
  return l;
}

// Two-sided sliders whose middle (0.5) has no target: low below, high above.
Levels TwoSided(double v, const char* low, const char* high) {
  Levels l;
  if (v < 0.5) AddLevel(&l, low, 1 - 2 * v);
  else AddLevel(&l, high, 2 * v - 1);
  return l;
}

// Adds the blended macro targets of `m` to `out`.
absl::Status BlendMacro(const Macro& m, TargetCache* targets, Offsets* out) {
  const Levels gender = {{"female", 1 - m.gender}, {"male", m.gender}};
  const Levels age = AgeLevels(m.age);
  const Levels muscle = ThreeLevels(m.muscle, "muscle");
  const Levels weight = ThreeLevels(m.weight, "weight");
  const Levels height = TwoSided(m.height, "minheight", "maxheight");
  const Levels proportions = TwoSided(m.proportions, "uncommonproportions", "idealproportions");
  const char* const races[3] = {"african", "asian", "caucasian"};
  auto add = [&](const std::string& name, double w) -> absl::Status {
    if (w <= 1e-9) return absl::OkStatus();
    SMD_ASSIGN_OR_RETURN(const Offsets* t, targets->Get(name));
    *out += static_cast<float>(w) * *t;
    return absl::OkStatus();
  };
  for (const auto& [g, wg] : gender) {
    if (wg <= 1e-9) continue;
    for (const auto& [a, wa] : age) {
      for (int r = 0; r < 3; ++r) {
        SMD_RETURN_IF_ERROR(add(absl::StrCat(races[r], "-", g, "-", a), m.race[r] * wg * wa));
      }
      for (const auto& [mu, wm] : muscle) {
        for (const auto& [we, ww] : weight) {
          const std::string gamw = absl::StrCat(g, "-", a, "-", mu, "-", we);
          const double w4 = wg * wa * wm * ww;
          SMD_RETURN_IF_ERROR(add(absl::StrCat("universal-", gamw), w4));
          for (const auto& [h, wh] : height) {
            SMD_RETURN_IF_ERROR(add(absl::StrCat("height/", gamw, "-", h), w4 * wh));
          }
          for (const auto& [p, wp] : proportions) {
            SMD_RETURN_IF_ERROR(add(absl::StrCat("proportions/", gamw, "-", p), w4 * wp));
          }
        }
      }
    }
  }
  return absl::OkStatus();
}

// Deterministic across standard libraries (std::uniform_real_distribution is not).
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  double Uniform() {  // [0, 1), SplitMix64
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

 private:
  uint64_t state_;
};

// MakeHuman's age slider from years: knots 11 years at 0.1875, 25 at 0.5, 90 at 1.
double AgeSliderFromYears(double years) {
  if (years <= 11) return std::max(0.0, (years - 1) / 10 * 0.1875);
  if (years <= 25) return 0.1875 + (years - 11) / 14 * 0.3125;
  return std::min(1.0, 0.5 + (years - 25) / 65 * 0.5);
}

double Stature(const Eigen::VectorXf& xyz, int n) {  // max - min y over the first n rows
  float lo = INFINITY, hi = -INFINITY;
  for (int v = 0; v < n; ++v) {
    lo = std::min(lo, xyz[3 * v + 1]);
    hi = std::max(hi, xyz[3 * v + 1]);
  }
  return hi - lo;
}

// ---- Rig --------------------------------------------------------------------------------

struct Bone {
  std::string name;
  std::string parent;
  std::string cube;              // CUBE strategy: helper group name
  std::vector<int> mean_of;      // MEAN strategy: base-mesh vertices
};

absl::StatusOr<std::vector<Bone>> ReadRig(const std::string& path) {
  SMD_ASSIGN_OR_RETURN(Json rig, ReadJson(path));
  if (!rig.is_object() || rig.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": expected an object of bones"));
  }
  std::vector<Bone> bones;
  for (auto it = rig.begin(); it != rig.end(); ++it) {
    const Json& b = it.value();
    Bone bone;
    bone.name = it.key();
    if (!b.is_object() || !b.contains("parent") || !b["parent"].is_string() ||
        !b.contains("head") || !b["head"].is_object()) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ": bone '", bone.name, "' lacks a string 'parent' or a 'head'"));
    }
    bone.parent = b["parent"].get<std::string>();
    const Json& head = b["head"];
    const std::string strategy =
        head.contains("strategy") && head["strategy"].is_string() ? head["strategy"].get<std::string>() : "";
    if (strategy == "CUBE" && head.contains("cube_name") && head["cube_name"].is_string()) {
      bone.cube = head["cube_name"].get<std::string>();
    } else if (strategy == "MEAN" && head.contains("vertex_indices") &&
               head["vertex_indices"].is_array() && !head["vertex_indices"].empty()) {
      for (const Json& v : head["vertex_indices"]) {
        if (!v.is_number_integer()) {
          return absl::InvalidArgumentError(
              absl::StrCat(path, ": bone '", bone.name, "' has a non-integer vertex index"));
        }
        bone.mean_of.push_back(v.get<int>());
      }
    } else {
      return absl::InvalidArgumentError(absl::StrCat(
          path, ": bone '", bone.name, "' head strategy '", strategy,
          "' is not CUBE with cube_name or MEAN with vertex_indices"));
    }
    bones.push_back(std::move(bone));
  }
  // Depth-first from the root, children in file order, so parents precede children.
  std::vector<Bone> ordered;
  std::vector<bool> used(bones.size(), false);
  std::vector<std::string> stack;
  for (size_t i = 0; i < bones.size(); ++i) {
    if (bones[i].parent.empty()) stack.push_back(bones[i].name);
  }
  if (stack.size() != 1) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": expected exactly one root bone, found ", stack.size()));
  }
  while (!stack.empty()) {
    const std::string name = stack.back();
    stack.pop_back();
    for (size_t i = 0; i < bones.size(); ++i) {
      if (!used[i] && bones[i].name == name) {
        used[i] = true;
        ordered.push_back(bones[i]);
      }
    }
    for (size_t i = bones.size(); i-- > 0;) {  // reversed: the stack pops file order
      if (!used[i] && bones[i].parent == name) stack.push_back(bones[i].name);
    }
  }
  if (ordered.size() != bones.size()) {
    for (size_t i = 0; i < bones.size(); ++i) {
      if (!used[i]) {
        return absl::InvalidArgumentError(absl::StrCat(
            path, ": bone '", bones[i].name, "' has unknown parent '", bones[i].parent, "'"));
      }
    }
  }
  return ordered;
}

// A regressor row over body vertices reproducing `target` exactly for positions `xyz`
// and, as far as k weights allow, the target's motion along every shape direction
// (`target_dirs` [3, S] against `dirs` [3 * tracked, S]): inverse-distance weights over
// the k nearest body vertices, then the least-norm change that makes sum(w) = 1,
// sum(w * x) = target and sum(w * d_c) = target_dir_c. Without the shape rows a joint
// inside a limb drifts several cm from its cube at +-2 std of the stature component.
std::vector<std::pair<int, float>> RegressorRow(const Eigen::VectorXf& xyz, int n,
                                                const Eigen::Vector3d& target,
                                                const Eigen::MatrixXf& dirs,
                                                const Eigen::MatrixXd& target_dirs, int k) {
  std::vector<std::pair<double, int>> d(n);
  for (int v = 0; v < n; ++v) {
    const Eigen::Vector3d p(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]);
    d[v] = {(p - target).norm(), v};
  }
  k = std::min(k, n);
  std::partial_sort(d.begin(), d.begin() + k, d.end());
  const int s = static_cast<int>(target_dirs.cols());
  Eigen::MatrixXd m(4 + 3 * s, k);
  Eigen::VectorXd b(4 + 3 * s);
  Eigen::VectorXd w0(k);
  b << target, 1.0, Eigen::Map<const Eigen::VectorXd>(target_dirs.data(), 3 * s);
  for (int i = 0; i < k; ++i) {
    const int v = d[i].second;
    m.block<3, 1>(0, i) = xyz.segment<3>(3 * v).cast<double>();
    m(3, i) = 1.0;
    for (int c = 0; c < s; ++c) {
      m.block<3, 1>(4 + 3 * c, i) = dirs.col(c).segment<3>(3 * v).cast<double>();
    }
    w0[i] = 1.0 / std::max(d[i].first, 1e-6);
  }
  w0 /= w0.sum();
  Eigen::VectorXd w = w0 + m.completeOrthogonalDecomposition().solve(b - m * w0);
  // The shape rows are ~100x smaller than the position rows, so the joint solve can leave
  // sum(w) and the template position slightly off: restore those four exactly.
  const Eigen::MatrixXd m4 = m.topRows(4);
  const Eigen::Vector4d r4 = b.head<4>() - m4 * w;
  w += m4.transpose() * (m4 * m4.transpose()).ldlt().solve(r4);
  std::vector<std::pair<int, float>> row;
  for (int i = 0; i < k; ++i) row.emplace_back(d[i].second, static_cast<float>(w[i]));
  return row;
}

}  // namespace

absl::StatusOr<BodyModel> ImportMakeHuman(const MakeHumanImportOptions& options,
                                          MakeHumanImportReport* report) {
  MakeHumanImportReport local_report;
  if (report == nullptr) report = &local_report;
  *report = MakeHumanImportReport();
  if (options.num_components < 1 || options.num_components >= options.num_samples) {
    return absl::InvalidArgumentError(absl::StrCat(
        "makehuman: need 1 <= num_components (", options.num_components, ") < num_samples (",
        options.num_samples, ")"));
  }
  const std::string& dir = options.asset_dir;
  const std::string obj_path = dir + "/3dobjs/base.obj";
  const std::string groups_path = dir + "/mesh_metadata/basemesh_vertex_groups.json";
  const std::string mirror_path = dir + "/mesh_metadata/hm08.mirror";
  const std::string rig_path = absl::StrCat(dir, "/rigs/standard/rig.", options.rig, ".json");
  const std::string weights_path =
      absl::StrCat(dir, "/rigs/standard/weights.", options.rig, ".json");

  SMD_ASSIGN_OR_RETURN(Mesh base, ReadObj(obj_path));
  SMD_ASSIGN_OR_RETURN(VertexGroups groups, ReadVertexGroups(groups_path));
  auto body_group = groups.find("body");
  if (body_group == groups.end()) {
    return absl::InvalidArgumentError(absl::StrCat(groups_path, ": no 'body' group"));
  }
  SMD_ASSIGN_OR_RETURN(SubMesh body, SelectVertices(base, body_group->second));
  const int n = body.mesh.num_vertices();
  const int base_n = base.num_vertices();
  SMD_ASSIGN_OR_RETURN(std::vector<Bone> bones, ReadRig(rig_path));
  const int j = static_cast<int>(bones.size());

  // Tracked vertices: the body, then every joint-cube vertex the rig uses.
  std::vector<int> tracked_of_base(base_n, -1);
  for (int v = 0; v < n; ++v) tracked_of_base[body.source_index[v]] = v;
  int num_tracked = n;
  std::map<std::string, std::vector<int>> cube_rows;  // cube -> tracked rows
  for (const Bone& bone : bones) {
    if (bone.cube.empty() || cube_rows.count(bone.cube)) continue;
    auto g = groups.find(bone.cube);
    if (g == groups.end() || g->second.empty()) {
      return absl::InvalidArgumentError(absl::StrCat(rig_path, ": bone '", bone.name,
                                                     "' uses cube '", bone.cube, "', which ",
                                                     groups_path, " does not define"));
    }
    std::vector<int>& rows = cube_rows[bone.cube];
    for (int v : g->second) {
      if (v >= base_n) {
        return absl::InvalidArgumentError(
            absl::StrCat(groups_path, ": group '", bone.cube, "' has vertex ", v,
                         " beyond base.obj's ", base_n));
      }
      if (tracked_of_base[v] < 0) tracked_of_base[v] = num_tracked++;
      rows.push_back(tracked_of_base[v]);
    }
  }
  for (const Bone& bone : bones) {
    for (int v : bone.mean_of) {
      if (v < 0 || v >= base_n) {
        return absl::InvalidArgumentError(absl::StrCat(rig_path, ": bone '", bone.name,
                                                       "' uses vertex ", v, " out of range"));
      }
      if (tracked_of_base[v] < 0) tracked_of_base[v] = num_tracked++;
    }
  }
  Eigen::VectorXf base_xyz(3 * num_tracked);
  for (int v = 0; v < base_n; ++v) {
    const int r = tracked_of_base[v];
    if (r >= 0) base_xyz.segment<3>(3 * r) = base.vertices.row(v).transpose();
  }

  // Sample adult bodies and blend their targets.
  TargetCache targets(dir + "/targets/macrodetails", tracked_of_base, num_tracked);
  const int k = options.num_samples;
  Eigen::MatrixXf x(3 * num_tracked, k);  // sampled meshes, decimetres
  std::vector<Macro> macros(k);
  Rng rng(options.seed);
  for (int s = 0; s < k; ++s) {
    Macro& m = macros[s];
    m.gender = rng.Uniform();
    m.age = AgeSliderFromYears(rng.Uniform(options.min_age_years, options.max_age_years));
    m.muscle = rng.Uniform();
    m.weight = rng.Uniform();
    m.height = rng.Uniform(options.min_height_slider, options.max_height_slider);
    m.proportions = rng.Uniform();
    double sum = 0;
    for (double& r : m.race) sum += (r = -std::log(1.0 - rng.Uniform()));  // Dirichlet(1,1,1)
    for (double& r : m.race) r /= sum;
    Offsets sample = base_xyz;
    SMD_RETURN_IF_ERROR(BlendMacro(m, &targets, &sample));
    x.col(s) = sample;
  }
  x *= static_cast<float>(kDecimetresToMetres);
  report->min_stature = INFINITY;
  for (int s = 0; s < k; ++s) {
    const double st = Stature(x.col(s), n);
    report->min_stature = std::min(report->min_stature, st);
    report->max_stature = std::max(report->max_stature, st);
  }
  const Eigen::VectorXf mean = x.rowwise().mean();
  x.colwise() -= mean;

  // PCA through the K x K Gram matrix of the body rows (K << 3N).
  const Eigen::MatrixXd xb = x.topRows(3 * n).cast<double>();
  const Eigen::MatrixXd gram = xb.transpose() * xb;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gram);
  if (eig.info() != Eigen::Success) return absl::InternalError("makehuman: PCA failed");
  const int sc = options.num_components;
  Eigen::MatrixXf dirs(3 * num_tracked, sc);  // unit-std directions, all tracked rows
  Eigen::MatrixXd coeff(k, sc);               // each sample's coefficients
  for (int c = 0; c < sc; ++c) {
    const int e = k - 1 - c;  // eigenvalues ascending
    Eigen::VectorXd v = eig.eigenvectors().col(e);
    // Sign: make the most correlated macro parameter correlate positively.
    Eigen::VectorXd cv = v * std::sqrt(static_cast<double>(k - 1));
    double best = 0;
    for (int p = 0; p < kNumMacroParams; ++p) {
      double mp = 0, cov = 0, var = 0;
      for (int s = 0; s < k; ++s) mp += MacroParam(macros[s], p) / k;
      for (int s = 0; s < k; ++s) {
        cov += (MacroParam(macros[s], p) - mp) * cv[s];
        var += (MacroParam(macros[s], p) - mp) * (MacroParam(macros[s], p) - mp);
      }
      const double r = cov / std::sqrt(var * (k - 1) + 1e-30);
      if (std::abs(r) > std::abs(best)) best = r;
    }
    if (best < 0) {
      v = -v;
      cv = -cv;
    }
    coeff.col(c) = cv;
    dirs.col(c) = (x.cast<double>() * v / std::sqrt(static_cast<double>(k - 1))).cast<float>();
  }

  BodyModel model;
  model.v_template.resize(n, 3);
  for (int v = 0; v < n; ++v) model.v_template.row(v) = mean.segment<3>(3 * v).transpose();
  model.faces = body.mesh.faces;
  model.shapedirs = dirs.topRows(3 * n);
  model.posedirs.resize(3 * n, 0);

  // Components described by their correlations with the sampled macro parameters.
  for (int c = 0; c < sc; ++c) {
    std::vector<std::pair<double, int>> r;
    for (int p = 0; p < kNumMacroParams; ++p) {
      double mp = 0, cov = 0, var = 0;
      for (int s = 0; s < k; ++s) mp += MacroParam(macros[s], p) / k;
      for (int s = 0; s < k; ++s) {
        const double dp = MacroParam(macros[s], p) - mp;
        cov += dp * coeff(s, c);
        var += dp * dp;
      }
      r.emplace_back(cov / std::sqrt(var * (k - 1) + 1e-30), p);
    }
    std::sort(r.begin(), r.end(), [](auto& a, auto& b) { return std::abs(a.first) > std::abs(b.first); });
    const Eigen::VectorXf lo = mean.topRows(3 * n) - 2.0f * model.shapedirs.col(c);
    const Eigen::VectorXf hi = mean.topRows(3 * n) + 2.0f * model.shapedirs.col(c);
    ShapeComponent comp;
    comp.name = absl::StrCat("pc", c + 1);
    comp.description = absl::StrFormat(
        "mostly %s (r=%+.2f), then %s (r=%+.2f); stature %.2f m at -2, %.2f m at +2",
        kMacroParamNames[r[0].second], r[0].first, kMacroParamNames[r[1].second], r[1].first,
        Stature(lo, n), Stature(hi, n));
    model.shape_components.push_back(std::move(comp));
  }

  // Joints: bone heads as regressor rows over body vertices.
  std::vector<Eigen::Triplet<float>> triplets;
  std::map<std::string, int> joint_index;
  for (int b = 0; b < j; ++b) {
    const Bone& bone = bones[b];
    joint_index[bone.name] = b;
    model.joint_names.push_back(bone.name);
    model.parents.push_back(bone.parent.empty() ? -1 : joint_index.at(bone.parent));
    std::vector<int> rows;
    if (!bone.cube.empty()) {
      rows = cube_rows.at(bone.cube);
    } else {
      for (int v : bone.mean_of) rows.push_back(tracked_of_base[v]);
    }
    const bool all_body = std::all_of(rows.begin(), rows.end(), [&](int r) { return r < n; });
    if (bone.cube.empty() && all_body) {
      for (int r : rows) triplets.emplace_back(b, r, 1.0f / rows.size());
      continue;
    }
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int r : rows) centroid += mean.segment<3>(3 * r).cast<double>();
    centroid /= rows.size();
    Eigen::MatrixXd cube_dirs = Eigen::MatrixXd::Zero(3, sc);
    for (int c = 0; c < sc; ++c) {
      for (int r : rows) cube_dirs.col(c) += dirs.col(c).segment<3>(3 * r).cast<double>();
    }
    cube_dirs /= rows.size();
    const auto row =
        RegressorRow(mean, n, centroid, dirs, cube_dirs, options.regressor_neighbours);
    Eigen::Vector3d regressed = Eigen::Vector3d::Zero();
    for (const auto& [v, w] : row) {
      triplets.emplace_back(b, v, w);
      regressed += w * mean.segment<3>(3 * v).cast<double>();
    }
    report->max_joint_error_template =
        std::max(report->max_joint_error_template, (regressed - centroid).norm());
    for (int c = 0; c < sc; ++c) {
      // Both sides are linear in the coefficient: compare the directions, times 2.
      Eigen::Vector3d cube_dir = Eigen::Vector3d::Zero(), joint_dir = Eigen::Vector3d::Zero();
      for (int r : rows) cube_dir += dirs.col(c).segment<3>(3 * r).cast<double>();
      cube_dir /= rows.size();
      for (const auto& [v, w] : row) joint_dir += w * dirs.col(c).segment<3>(3 * v).cast<double>();
      for (double beta : {-2.0, 2.0}) {
        const double err = (regressed - centroid + beta * (joint_dir - cube_dir)).norm();
        report->max_joint_error_shapes = std::max(report->max_joint_error_shapes, err);
      }
    }
  }
  model.j_regressor.resize(j, n);
  model.j_regressor.setFromTriplets(triplets.begin(), triplets.end());

  // Skinning weights.
  SMD_ASSIGN_OR_RETURN(Json wjson, ReadJson(weights_path));
  if (!wjson.is_object() || !wjson.contains("weights") || !wjson["weights"].is_object()) {
    return absl::InvalidArgumentError(absl::StrCat(weights_path, ": no 'weights' object"));
  }
  model.weights = Eigen::MatrixXf::Zero(n, j);
  for (auto it = wjson["weights"].begin(); it != wjson["weights"].end(); ++it) {
    auto ji = joint_index.find(it.key());
    if (ji == joint_index.end()) {
      return absl::InvalidArgumentError(
          absl::StrCat(weights_path, ": weights for unknown bone '", it.key(), "'"));
    }
    if (!it.value().is_array()) {
      return absl::InvalidArgumentError(
          absl::StrCat(weights_path, ": bone '", it.key(), "' weights are not a list"));
    }
    for (const Json& pair : it.value()) {
      if (!pair.is_array() || pair.size() != 2 || !pair[0].is_number_integer() ||
          !pair[1].is_number()) {
        return absl::InvalidArgumentError(absl::StrCat(
            weights_path, ": bone '", it.key(), "' has an entry that is not [vertex, weight]"));
      }
      const int v = pair[0].get<int>();
      const double w = pair[1].get<double>();
      if (v < 0 || v >= base_n || !std::isfinite(w) || w < 0) {
        return absl::InvalidArgumentError(absl::StrCat(weights_path, ": bone '", it.key(),
                                                       "' has vertex ", v, " weight ", w,
                                                       " (vertex out of range or bad weight)"));
      }
      const int r = tracked_of_base[v];
      if (r >= 0 && r < n) model.weights(r, ji->second) += static_cast<float>(w);
    }
  }
  std::vector<int> weighted;
  for (int v = 0; v < n; ++v) {
    if (model.weights.row(v).sum() > 0) weighted.push_back(v);
  }
  if (weighted.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(weights_path, ": no body vertex has weights"));
  }
  for (int v = 0; v < n; ++v) {
    const float sum = model.weights.row(v).sum();
    if (sum > 0) {
      model.weights.row(v) /= sum;
      continue;
    }
    ++report->unweighted_vertices;
    // Unweighted: copy the nearest weighted vertex (rows already normalised or to be).
    int best = weighted[0];
    float best_d = INFINITY;
    for (int u : weighted) {
      const float d = (model.v_template.row(u) - model.v_template.row(v)).squaredNorm();
      if (d < best_d) best_d = d, best = u;
    }
    model.weights.row(v) = model.weights.row(best) / model.weights.row(best).sum();
  }

  // Mirrors.
  {
    SMD_ASSIGN_OR_RETURN(std::string text, ReadFileToString(mirror_path));
    std::vector<int> base_mirror(base_n, -1);
    const char* p = text.c_str();
    int line = 0;
    while (*p != '\0') {
      ++line;
      char* q;
      const long a = std::strtol(p, &q, 10);
      const char* after_a = q;
      const long m = std::strtol(after_a, &q, 10);
      if (q == after_a || a < 0 || a >= base_n || m < 0 || m >= base_n) {
        return absl::InvalidArgumentError(
            absl::StrCat(mirror_path, ":", line, ": expected 'vertex mirror side'"));
      }
      base_mirror[a] = static_cast<int>(m);
      const char* end = std::strchr(q, '\n');
      p = end == nullptr ? q + std::strlen(q) : end + 1;
    }
    model.vertex_mirror.resize(n);
    for (int v = 0; v < n && !model.vertex_mirror.empty(); ++v) {
      const int m = base_mirror[body.source_index[v]];
      const int r = m < 0 ? -1 : tracked_of_base[m];
      if (r < 0 || r >= n) model.vertex_mirror.clear();
      else model.vertex_mirror[v] = r;
    }
    if (!internal::IsInvolution(model.vertex_mirror, n)) model.vertex_mirror.clear();
    if (!model.vertex_mirror.empty()) {
      report->mirror_error = internal::MirrorError(model.v_template, model.vertex_mirror);
    }
  }
  std::vector<std::pair<std::string, std::string>> pairs = {{"Left", "Right"}};
  for (const std::string& name : model.joint_names) {
    // CMU-style short names: LHipJoint / RHipJoint, LThumb / RThumb.
    if (name.size() > 1 && name[0] == 'L' && std::isupper(static_cast<unsigned char>(name[1]))) {
      pairs.emplace_back(name, "R" + name.substr(1));
    }
  }
  model.joint_mirror = internal::MirrorJointsByName(model.joint_names, pairs);

  uint64_t hash = internal::Fnv1a64(absl::StrCat("makehuman:", options.rig, ":", n, ":", j));
  hash = internal::Fnv1a64(
      absl::string_view(reinterpret_cast<const char*>(model.v_template.data()),
                        sizeof(float) * model.v_template.size()),
      hash);
  hash = internal::Fnv1a64(
      absl::string_view(reinterpret_cast<const char*>(model.shapedirs.data()),
                        sizeof(float) * model.shapedirs.size()),
      hash);
  model.id = absl::StrCat("makehuman-", options.rig, "-", internal::HashHex(hash));
  return model;
}

}  // namespace smd
