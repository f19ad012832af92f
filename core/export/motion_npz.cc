#include "core/export/motion_npz.h"

#include "absl/strings/str_cat.h"
#include "core/util/npz.h"
#include "core/util/status_macros.h"

namespace smd {

absl::Status WriteMotionNpz(const MeshMotion& m, const std::string& path) {
  const int64_t F = m.num_frames(), N = m.num_vertices(), J = m.num_joints();
  NpzArrays arrays;
  arrays["vertices"] = MakeNpyArray<float>({F, N, 3}, m.vertices.data());
  arrays["joints"] = MakeNpyArray<float>({F, J, 3}, m.joints.data());
  arrays["root_rotation"] = MakeNpyArray<float>({F, 3}, m.root_rotation.data());
  arrays["root_translation"] = MakeNpyArray<float>({F, 3}, m.root_translation.data());
  arrays["faces"] = MakeNpyArray<int32_t>({static_cast<int64_t>(m.faces.rows()), 3}, m.faces.data());
  std::vector<int32_t> parents(m.parents.begin(), m.parents.end());
  arrays["parents"] = MakeNpyArray<int32_t>({static_cast<int64_t>(parents.size())}, parents);
  arrays["joint_names"] =
      MakeNpyStringArray({static_cast<int64_t>(m.joint_names.size())}, m.joint_names);
  const double fps = m.fps;
  arrays["fps"] = MakeNpyArray<double>({}, &fps);
  return WriteNpz(path, arrays, /*compress=*/true);
}

absl::StatusOr<MeshMotion> ReadMotionNpz(const std::string& path) {
  SMD_ASSIGN_OR_RETURN(NpzArrays arrays, ReadNpz(path));
  auto get = [&](const std::string& name, int ndim, int last) -> absl::StatusOr<const NpyArray*> {
    auto it = arrays.find(name);
    if (it == arrays.end()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": array \"", name, "\" is missing"));
    }
    if (it->second.ndim() != ndim || (last > 0 && it->second.shape.back() != last)) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": array \"", name, "\" has the wrong shape"));
    }
    return &it->second;
  };
  MeshMotion m;
  SMD_ASSIGN_OR_RETURN(const NpyArray* v, get("vertices", 3, 3));
  SMD_ASSIGN_OR_RETURN(const NpyArray* j, get("joints", 3, 3));
  SMD_ASSIGN_OR_RETURN(const NpyArray* rr, get("root_rotation", 2, 3));
  SMD_ASSIGN_OR_RETURN(const NpyArray* rt, get("root_translation", 2, 3));
  SMD_ASSIGN_OR_RETURN(const NpyArray* faces, get("faces", 2, 3));
  SMD_ASSIGN_OR_RETURN(const NpyArray* parents, get("parents", 1, 0));
  SMD_ASSIGN_OR_RETURN(const NpyArray* names, get("joint_names", 1, 0));
  SMD_ASSIGN_OR_RETURN(const NpyArray* fps, get("fps", 0, 0));
  const int64_t F = v->shape[0];
  if (j->shape[0] != F || rr->shape[0] != F || rt->shape[0] != F) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": arrays disagree on the frame count"));
  }
  auto rows = [](const NpyArray* a, int64_t r) {
    std::vector<float> f = a->ToFloat();
    return MeshMotion::Rows(Eigen::Map<MeshMotion::Rows>(f.data(), r, f.size() / std::max<int64_t>(1, r)));
  };
  m.vertices = rows(v, F);
  m.joints = rows(j, F);
  m.root_rotation = rows(rr, F);
  m.root_translation = rows(rt, F);
  std::vector<int64_t> f = faces->ToInt64();
  m.faces.resize(faces->shape[0], 3);
  for (size_t i = 0; i < f.size(); ++i) m.faces.data()[i] = static_cast<int32_t>(f[i]);
  for (int64_t p : parents->ToInt64()) m.parents.push_back(static_cast<int>(p));
  m.joint_names = names->ToStrings();
  m.fps = fps->ToDouble()[0];
  return m;
}

}  // namespace smd
