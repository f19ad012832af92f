#include "client/motion_request.h"

#include <cstring>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "core/geometry/mesh_io.h"
#include "core/util/status_macros.h"

namespace smd::client {
namespace {

absl::Status ParseShape(const std::string& text, const v1::ModelInfo& info, v1::ShapeParameters* out) {
  const int n = info.num_shape_components();
  std::vector<float> values;
  bool named = false;
  for (absl::string_view item : absl::StrSplit(text, ',', absl::SkipWhitespace())) {
    item = absl::StripAsciiWhitespace(item);
    std::vector<std::string> parts = absl::StrSplit(item, absl::MaxSplits('=', 1));
    float value = 0;
    if (parts.size() == 2) {
      named = true;
      int index = -1;
      for (int c = 0; c < info.shape_components_size(); ++c) {
        if (info.shape_components(c).name() == parts[0]) index = c;
      }
      if (index < 0) {
        std::string known;
        for (const auto& c : info.shape_components()) absl::StrAppend(&known, known.empty() ? "" : ", ", c.name());
        return absl::InvalidArgumentError(absl::StrCat("--shape: no component \"", parts[0], "\" (the model has: ", known, ")"));
      }
      if (!absl::SimpleAtof(parts[1], &value)) {
        return absl::InvalidArgumentError(absl::StrCat("--shape: \"", parts[1], "\" is not a number"));
      }
      if (static_cast<int>(values.size()) <= index) values.resize(index + 1, 0.0f);
      values[index] = value;
    } else {
      if (named) return absl::InvalidArgumentError("--shape: mix of name=value and plain values");
      if (!absl::SimpleAtof(item, &value)) {
        return absl::InvalidArgumentError(absl::StrCat("--shape: \"", item, "\" is not a number"));
      }
      values.push_back(value);
    }
  }
  if (static_cast<int>(values.size()) > n) {
    return absl::InvalidArgumentError(absl::StrCat("--shape: ", values.size(), " values, the model has ", n, " components"));
  }
  for (float v : values) out->add_values(v);
  return absl::OkStatus();
}

absl::Status SetMesh(const std::string& path, const v1::ModelInfo& info, v1::TargetBody* body) {
  SMD_ASSIGN_OR_RETURN(Mesh mesh, ReadMesh(path));
  if (mesh.vertices.rows() != info.num_vertices()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--mesh ", path, ": ", mesh.vertices.rows(), " vertices, the model's body has ", info.num_vertices(),
        " (the mesh must be in the model's topology: `smd-client info`, GetBody)"));
  }
  body->set_vertices(std::string(reinterpret_cast<const char*>(mesh.vertices.data()),
                                 mesh.vertices.size() * sizeof(float)));
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<v1::GenerateMotionRequest> BuildRequest(const MotionRequestArgs& args,
                                                       const v1::ModelInfo& info,
                                                       const v1::Body& body) {
  v1::GenerateMotionRequest r;
  if (args.text.empty() == args.action.empty()) {
    return absl::InvalidArgumentError("give exactly one of --text and --action");
  }
  if (!args.text.empty()) r.set_text(args.text);
  if (!args.action.empty()) r.set_action(args.action);
  if (args.frames > 0 && args.seconds > 0) return absl::InvalidArgumentError("give --frames or --seconds, not both");
  if (args.frames > 0) {
    r.set_frames(args.frames);
  } else {
    r.set_seconds(static_cast<float>(args.seconds > 0 ? args.seconds : kDefaultSeconds));
  }
  if (!args.mesh.empty() && !args.shape.empty()) return absl::InvalidArgumentError("give --mesh or --shape, not both");
  if (!args.mesh.empty()) {
    SMD_RETURN_IF_ERROR(SetMesh(args.mesh, info, r.mutable_body()));
  } else if (!args.shape.empty()) {
    SMD_RETURN_IF_ERROR(ParseShape(args.shape, info, r.mutable_body()->mutable_shape()));
  } else {
    r.mutable_body()->set_vertices(body.vertices());
  }
  if (args.seed.has_value()) r.set_seed(*args.seed);
  if (args.sampler == "ddpm") {
    r.set_sampler(v1::SAMPLER_DDPM);
  } else if (args.sampler == "ddim") {
    r.set_sampler(v1::SAMPLER_DDIM);
  } else if (!args.sampler.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("--sampler ", args.sampler, ": expected ddpm or ddim"));
  }
  r.set_steps(args.steps);
  if (args.guidance_dynamic.has_value()) r.set_guidance_dynamic(*args.guidance_dynamic);
  if (args.guidance_shape.has_value()) r.set_guidance_shape(*args.guidance_shape);
  r.mutable_outputs()->set_vertices(args.vertices);
  r.mutable_outputs()->set_joints(args.joints);
  r.mutable_outputs()->set_vertex_format(v1::VERTEX_FORMAT_FLOAT32);
  return r;
}

absl::StatusOr<MeshMotion> ToMeshMotion(const StreamedMotion& s, const v1::Body& body, double fps) {
  const int frames = s.frames, n = body.num_vertices(), joints = body.joint_names_size();
  if (frames == 0 || s.vertices.size() != static_cast<size_t>(frames) * n * 3) {
    return absl::InvalidArgumentError(absl::StrCat("the streamed motion has ", s.vertices.size(), " vertex values for ",
                                                   frames, " frames of ", n, " vertices"));
  }
  MeshMotion m;
  m.fps = fps;
  const auto rows = [&](const std::vector<float>& v, int cols) {
    return MeshMotion::Rows(Eigen::Map<const MeshMotion::Rows>(v.data(), frames, cols));
  };
  m.vertices = rows(s.vertices, 3 * n);
  if (s.joints.size() == static_cast<size_t>(frames) * joints * 3) m.joints = rows(s.joints, 3 * joints);
  if (s.root_rotation.size() == static_cast<size_t>(frames) * 3) m.root_rotation = rows(s.root_rotation, 3);
  if (s.root_translation.size() == static_cast<size_t>(frames) * 3) m.root_translation = rows(s.root_translation, 3);
  const size_t triangles = body.faces().size() / (3 * sizeof(uint32_t));
  m.faces.resize(static_cast<Eigen::Index>(triangles), 3);
  std::memcpy(m.faces.data(), body.faces().data(), triangles * 3 * sizeof(uint32_t));
  m.parents.assign(body.parents().begin(), body.parents().end());
  m.joint_names.assign(body.joint_names().begin(), body.joint_names().end());
  if (body.rest_joints().size() == static_cast<size_t>(joints) * 3 * sizeof(float)) {
    m.rest_joints.resize(1, 3 * joints);
    std::memcpy(m.rest_joints.data(), body.rest_joints().data(), body.rest_joints().size());
  }
  return m;
}

}  // namespace smd::client
