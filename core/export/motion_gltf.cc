#include "core/export/motion_gltf.h"

#include <cmath>
#include <cstring>
#include <map>
#include <sstream>
#include <vector>

#include <Eigen/Geometry>
#include <tiny_gltf.h>

#include "absl/strings/str_cat.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

using Rows = MeshMotion::Rows;

// Area-weighted vertex normals of one frame (unit length; +Y where a vertex has no area).
std::vector<float> VertexNormals(const float* v, int n, const Faces& faces) {
  std::vector<float> normals(3 * static_cast<size_t>(n), 0.0f);
  for (int t = 0; t < faces.rows(); ++t) {
    const int a = faces(t, 0), b = faces(t, 1), c = faces(t, 2);
    const Eigen::Vector3f pa(v + 3 * a), pb(v + 3 * b), pc(v + 3 * c);
    const Eigen::Vector3f area = (pb - pa).cross(pc - pa);  // twice the area, outwards
    for (int i : {a, b, c}) Eigen::Map<Eigen::Vector3f>(&normals[3 * i]) += area;
  }
  for (int i = 0; i < n; ++i) {
    Eigen::Map<Eigen::Vector3f> m(&normals[3 * i]);
    const float len = m.norm();
    m = len > 1e-12f ? Eigen::Vector3f(m / len) : Eigen::Vector3f::UnitY();
  }
  return normals;
}

// Appends `values` to the single buffer as a new buffer view and accessor; returns the
// accessor's index. `count` elements of `type` (TINYGLTF_TYPE_*), float unless `indices`.
int AddAccessor(tinygltf::Model* model, const void* data, size_t bytes, int count, int type,
                int component, int target, bool with_bounds, const float* floats = nullptr,
                int width = 0) {
  std::vector<unsigned char>& buffer = model->buffers[0].data;
  const size_t offset = buffer.size();  // every element is 4 bytes, so always aligned
  buffer.resize(offset + bytes);
  std::memcpy(buffer.data() + offset, data, bytes);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = bytes;
  view.target = target;
  model->bufferViews.push_back(view);
  tinygltf::Accessor accessor;
  accessor.bufferView = static_cast<int>(model->bufferViews.size()) - 1;
  accessor.componentType = component;
  accessor.count = count;
  accessor.type = type;
  if (with_bounds) {
    // Required by the spec for POSITION and for animation inputs.
    accessor.minValues.assign(width, INFINITY);
    accessor.maxValues.assign(width, -INFINITY);
    for (int i = 0; i < count; ++i) {
      for (int c = 0; c < width; ++c) {
        const double x = floats[static_cast<size_t>(i) * width + c];
        accessor.minValues[c] = std::min(accessor.minValues[c], x);
        accessor.maxValues[c] = std::max(accessor.maxValues[c], x);
      }
    }
  }
  model->accessors.push_back(accessor);
  return static_cast<int>(model->accessors.size()) - 1;
}

int AddVec3(tinygltf::Model* model, const std::vector<float>& v, bool with_bounds) {
  return AddAccessor(model, v.data(), v.size() * sizeof(float), static_cast<int>(v.size() / 3),
                     TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT,
                     TINYGLTF_TARGET_ARRAY_BUFFER, with_bounds, v.data(), 3);
}

absl::Status Validate(const MeshMotion& m) {
  if (m.num_frames() == 0 || m.num_vertices() == 0 || m.faces.rows() == 0) {
    return absl::InvalidArgumentError("glb export: the motion has no frames, vertices or faces");
  }
  if (!(m.fps > 0)) return absl::InvalidArgumentError(absl::StrCat("glb export: fps ", m.fps, " <= 0"));
  if (m.faces.minCoeff() < 0 || m.faces.maxCoeff() >= m.num_vertices()) {
    return absl::InvalidArgumentError(absl::StrCat("glb export: a face index is outside [0, ",
                                                   m.num_vertices(), ")"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status WriteMotionGlb(const MeshMotion& motion, const std::string& path) {
  SMD_RETURN_IF_ERROR(Validate(motion));
  const int frames = motion.num_frames(), n = motion.num_vertices();
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "smd";
  model.asset.extras = tinygltf::Value(tinygltf::Value::Object{
      {"fps", tinygltf::Value(motion.fps)},
      {"frames", tinygltf::Value(frames)},
      {"generator", tinygltf::Value(std::string("smd"))}});
  model.buffers.resize(1);

  std::vector<uint32_t> indices(motion.faces.data(), motion.faces.data() + motion.faces.size());
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.indices = AddAccessor(&model, indices.data(), indices.size() * sizeof(uint32_t),
                                  static_cast<int>(indices.size()), TINYGLTF_TYPE_SCALAR,
                                  TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                  TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, false);
  const float* base = motion.vertices.row(0).data();
  const std::vector<float> base_positions(base, base + 3 * n);
  const std::vector<float> base_normals = VertexNormals(base, n, motion.faces);
  primitive.attributes["POSITION"] = AddVec3(&model, base_positions, true);
  primitive.attributes["NORMAL"] = AddVec3(&model, base_normals, false);
  std::vector<float> delta(3 * static_cast<size_t>(n));
  for (int f = 0; f < frames; ++f) {
    const float* v = motion.vertices.row(f).data();
    const std::vector<float> normals = VertexNormals(v, n, motion.faces);
    std::map<std::string, int> target;
    for (size_t i = 0; i < delta.size(); ++i) delta[i] = v[i] - base[i];
    target["POSITION"] = AddVec3(&model, delta, true);
    for (size_t i = 0; i < delta.size(); ++i) delta[i] = normals[i] - base_normals[i];
    target["NORMAL"] = AddVec3(&model, delta, false);
    primitive.targets.push_back(target);
  }
  tinygltf::Mesh mesh;
  mesh.name = "body";
  mesh.primitives.push_back(primitive);
  mesh.weights.assign(frames, 0.0);
  model.meshes.push_back(mesh);
  tinygltf::Node node;
  node.name = "body";
  node.mesh = 0;
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  // Keyframe f at f / fps selects morph target f alone.
  std::vector<float> times(frames), weights(static_cast<size_t>(frames) * frames, 0.0f);
  for (int f = 0; f < frames; ++f) {
    times[f] = static_cast<float>(f / motion.fps);
    weights[static_cast<size_t>(f) * frames + f] = 1.0f;
  }
  tinygltf::AnimationSampler sampler;
  sampler.input = AddAccessor(&model, times.data(), times.size() * sizeof(float), frames,
                              TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_FLOAT, 0, true,
                              times.data(), 1);
  sampler.output = AddAccessor(&model, weights.data(), weights.size() * sizeof(float),
                               static_cast<int>(weights.size()), TINYGLTF_TYPE_SCALAR,
                               TINYGLTF_COMPONENT_TYPE_FLOAT, 0, false);
  sampler.interpolation = "LINEAR";
  tinygltf::AnimationChannel channel;
  channel.sampler = 0;
  channel.target_node = 0;
  channel.target_path = "weights";
  tinygltf::Animation animation;
  animation.name = "motion";
  animation.samplers.push_back(sampler);
  animation.channels.push_back(channel);
  model.animations.push_back(animation);

  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/false, /*writeBinary=*/true)) {
    return absl::InternalError(absl::StrCat(path, ": glTF serialisation failed"));
  }
  return WriteFileAtomically(path, out.str());
}

absl::StatusOr<MeshMotion> ReadMotionGlb(const std::string& path) {
  SMD_ASSIGN_OR_RETURN(std::string bytes, ReadFileToString(path));
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string error, warning;
  if (!loader.LoadBinaryFromMemory(&model, &error, &warning,
                                   reinterpret_cast<const unsigned char*>(bytes.data()),
                                   static_cast<unsigned int>(bytes.size()))) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not a readable .glb: ", error));
  }
  const auto bad = [&](absl::string_view what) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not an smd motion: ", what));
  };
  if (model.meshes.size() != 1 || model.meshes[0].primitives.size() != 1) return bad("one mesh expected");
  const tinygltf::Primitive& p = model.meshes[0].primitives[0];
  // Float (or uint32 index) data of an accessor, checked against the expected size.
  const auto data = [&](int index, int component, size_t elements) -> absl::StatusOr<const unsigned char*> {
    if (index < 0 || index >= static_cast<int>(model.accessors.size())) return bad("accessor index");
    const tinygltf::Accessor& a = model.accessors[index];
    const tinygltf::BufferView& v = model.bufferViews[a.bufferView];
    const size_t components = tinygltf::GetNumComponentsInType(a.type);
    if (a.componentType != component || a.count * components != elements ||
        v.byteOffset + a.byteOffset + elements * 4 > model.buffers[v.buffer].data.size()) {
      return bad(absl::StrCat("accessor ", index, " has the wrong type or size"));
    }
    return model.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset;
  };
  const auto position = p.attributes.find("POSITION");
  if (position == p.attributes.end()) return bad("no POSITION");
  const int n = static_cast<int>(model.accessors[position->second].count);
  const int frames = static_cast<int>(p.targets.size());
  const int triangles = static_cast<int>(model.accessors[p.indices].count / 3);
  if (frames == 0) return bad("no morph targets");
  MeshMotion motion;
  const tinygltf::Value& fps = model.asset.extras.Get("fps");
  if (!fps.IsNumber()) return bad("asset.extras.fps missing");
  motion.fps = fps.GetNumberAsDouble();
  SMD_ASSIGN_OR_RETURN(const unsigned char* idx,
                       data(p.indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, 3 * static_cast<size_t>(triangles)));
  motion.faces.resize(triangles, 3);
  std::memcpy(motion.faces.data(), idx, 12 * static_cast<size_t>(triangles));
  SMD_ASSIGN_OR_RETURN(const unsigned char* base_bytes,
                       data(position->second, TINYGLTF_COMPONENT_TYPE_FLOAT, 3 * static_cast<size_t>(n)));
  const float* base = reinterpret_cast<const float*>(base_bytes);
  motion.vertices.resize(frames, 3 * n);
  for (int f = 0; f < frames; ++f) {
    const auto target = p.targets[f].find("POSITION");
    if (target == p.targets[f].end()) return bad(absl::StrCat("morph target ", f, " has no POSITION"));
    SMD_ASSIGN_OR_RETURN(const unsigned char* d,
                         data(target->second, TINYGLTF_COMPONENT_TYPE_FLOAT, 3 * static_cast<size_t>(n)));
    const float* delta = reinterpret_cast<const float*>(d);
    for (int i = 0; i < 3 * n; ++i) motion.vertices(f, i) = base[i] + delta[i];
  }
  return motion;
}

}  // namespace smd
