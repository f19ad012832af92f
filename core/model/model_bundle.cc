#include "core/model/model_bundle.h"

#include <cmath>
#include <cstring>
#include <memory>
#include <unordered_set>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "core/diffusion/noise_schedule.h"
#include "core/geometry/topology.h"
#include "core/motion/foot_contact.h"
#include "core/model/module_arrays.h"
#include "core/util/array_file.h"
#include "core/util/json_fields.h"
#include "core/util/status_macros.h"
#include "core/util/torch_status.h"

namespace smd {
namespace {

std::string Hex(uint64_t v) { return absl::StrFormat("%016x", v); }

absl::StatusOr<uint64_t> ParseHex(const nlohmann::json& j, const std::string& key,
                                  const std::string& source) {
  if (!j.contains(key) || !j[key].is_string()) {
    return absl::DataLossError(absl::StrCat(source, ": metadata field \"", key, "\" is missing"));
  }
  return std::stoull(j[key].get<std::string>(), nullptr, 16);
}

// The entries of a shape model, in its own file (prefix "") or in a bundle ("shape/").
void PutShapeModel(NpzArrays& arrays, const std::string& prefix, ShapeModel& model) {
  nlohmann::json meta;
  meta["config"] = nlohmann::json::parse(ShapeAutoencoderConfigToJson(model.config));
  meta["body_model_id"] = model.body_model_id;
  meta["topology_hash"] = Hex(model.topology_hash);
  arrays[prefix + "meta"] = MakeStringArray(meta.dump(2));
  arrays[prefix + "mean"] = TensorToArray(model.mean);
  arrays[prefix + "std"] = TensorToArray(model.std);
  PutModule(arrays, prefix + "net/", *model.net);
}

absl::Status Expect(bool ok, const std::string& source, const std::string& what) {
  if (ok) return absl::OkStatus();
  return absl::DataLossError(absl::StrCat(source, ": ", what));
}

// GetTensor, refusing any dtype but float32 (what the geometry code reads).
absl::StatusOr<torch::Tensor> GetFloatTensor(const NpzArrays& arrays, const std::string& key,
                                             const std::string& source) {
  SMD_ASSIGN_OR_RETURN(torch::Tensor t, GetTensor(arrays, key, source));
  SMD_RETURN_IF_ERROR(Expect(t.scalar_type() == torch::kFloat32, source,
                             absl::StrCat("entry \"", key, "\" is not float32")));
  return t;
}

// ReadArrayFile, with what to do about a model file from before smd wrote its own format.
absl::StatusOr<NpzArrays> ReadModelArrays(const std::string& path, absl::string_view magic,
                                          uint32_t version) {
  absl::StatusOr<NpzArrays> arrays = ReadArrayFile(path, magic, version);
  if (absl::IsFailedPrecondition(arrays.status())) {
    return absl::FailedPreconditionError(absl::StrCat(
        arrays.status().message(), ". Older model files held LibTorch archives, which smd no "
        "longer reads (a crafted one could crash LibTorch's reader). Make it again with the "
        "command that made it: smd train-shape trains again (the same config and seed give the "
        "same model), smd train resumes from its last checkpoint and writes the bundle again"));
  }
  return arrays;
}

// meta["generation_defaults"], checked: a bundle whose defaults cannot run is refused at
// load, not at its first request. Absent: GenerationDefaults' own values.
absl::StatusOr<GenerationDefaults> ParseGenerationDefaults(const nlohmann::json& meta, int diffusion_steps,
                                                           const std::string& source) {
  GenerationDefaults d;
  if (!meta.contains("generation_defaults")) return d;
  const nlohmann::json& j = meta["generation_defaults"];
  const std::string field = source + ": metadata generation_defaults";
  if (!j.is_object()) return absl::DataLossError(absl::StrCat(field, " is not an object"));
  if (j.contains("sampler")) {
    if (!j["sampler"].is_string()) return absl::DataLossError(absl::StrCat(field, ".sampler is not a string"));
    absl::StatusOr<SamplerKind> kind = ParseSamplerKind(j["sampler"].get<std::string>());
    if (!kind.ok()) return absl::DataLossError(absl::StrCat(field, ".sampler: ", kind.status().message()));
    d.sampler.kind = *kind;
  }
  if (j.contains("steps")) {
    if (!j["steps"].is_number_integer()) return absl::DataLossError(absl::StrCat(field, ".steps is not an integer"));
    d.sampler.steps = j["steps"].get<int>();
  }
  if (d.sampler.steps < 1 || d.sampler.steps > diffusion_steps) {
    return absl::DataLossError(absl::StrCat(field, ".steps ", d.sampler.steps, " is outside [1, ", diffusion_steps, "]"));
  }
  for (auto [key, value] : {std::pair{"guidance_dynamic", &d.guidance.dynamic},
                            std::pair{"guidance_shape", &d.guidance.shape}}) {
    if (!j.contains(key)) continue;
    if (!j[key].is_number()) return absl::DataLossError(absl::StrCat(field, ".", key, " is not a number"));
    *value = j[key].get<float>();
  }
  if (absl::Status g = ValidateGuidance(d.guidance); !g.ok()) {
    return absl::DataLossError(absl::StrCat(field, ": ", g.message()));
  }
  return d;
}

// The prompt mapper of a bundle's vocabulary. A bundle stores the mapper's WordNet index
// ("prompt_index", written since 22 Dec 2026), because building it takes a WordNet look-up
// per word and part of speech and would make loading grow with the vocabulary; an older
// bundle, or one written without WordNet, gets the index built here.
absl::StatusOr<std::shared_ptr<const PromptMapper>> MakePromptMapper(const nlohmann::json& meta,
                                                                     const TextVocabulary& vocabulary,
                                                                     const WordNet* wordnet,
                                                                     const std::string& path) {
  auto stored = meta.find("prompt_index");
  if (stored == meta.end() || wordnet == nullptr) return std::make_shared<const PromptMapper>(vocabulary, wordnet);
  SMD_RETURN_IF_ERROR(Expect(stored->is_object(), path, "prompt_index must be an object"));
  const std::unordered_set<std::string> known(vocabulary.words().begin(), vocabulary.words().end());
  PromptMapper::LemmaIndex index;
  for (const auto& [key, word] : stored->items()) {
    SMD_RETURN_IF_ERROR(Expect(word.is_string() && known.count(word.get<std::string>()) > 0, path,
                               absl::StrCat("prompt_index maps \"", key, "\" onto ", word.dump(),
                                            ", which is not a word of the vocabulary")));
    index.emplace(key, word.get<std::string>());
  }
  return std::make_shared<const PromptMapper>(vocabulary, wordnet, std::move(index));
}

}  // namespace

BundleBody BundleBody::FromBodyModel(const BodyModel& body) {
  BundleBody b;
  b.body_model_id = body.id;
  b.topology_hash = TopologyHash(body.faces, body.num_vertices());
  b.template_vertices =
      torch::from_blob(const_cast<float*>(body.v_template.data()), {body.num_vertices(), 3},
                       torch::kFloat32)
          .clone();
  b.faces = torch::from_blob(const_cast<int32_t*>(body.faces.data()),
                             {static_cast<int64_t>(body.faces.rows()), 3}, torch::kInt32)
                .to(torch::kInt64);
  Eigen::MatrixXf dense = Eigen::MatrixXf(body.j_regressor);  // column-major [J, N]
  b.joint_regressor = torch::from_blob(dense.data(), {dense.cols(), dense.rows()}, torch::kFloat32)
                          .t()
                          .contiguous();
  // weights is column-major [N, J]: read as [J, N] and transpose.
  b.skinning_weights = torch::from_blob(const_cast<float*>(body.weights.data()),
                                        {body.weights.cols(), body.weights.rows()}, torch::kFloat32)
                           .t()
                           .contiguous();
  b.parents = body.parents;
  b.joint_names = body.joint_names;
  const FootVertexSets feet = FootVertices(body);
  b.left_foot = feet.left;
  b.right_foot = feet.right;
  // shapedirs is column-major [N * 3, S]: column s is component s's [N, 3] offsets.
  const Eigen::MatrixXf& dirs = body.shapedirs;
  b.shape_directions = torch::from_blob(const_cast<float*>(dirs.data()),
                                        {dirs.cols(), body.num_vertices(), 3}, torch::kFloat32)
                           .clone();
  b.shape_components = body.shape_components;
  return b;
}

absl::StatusOr<LegRig> BundleBody::Legs() const {
  if (!skinning_weights.defined()) {
    return absl::FailedPreconditionError(
        "the model bundle has no skinning weights (it was written before smd stored them); "
        "rerun its smd train command, which resumes at the end and writes the bundle again");
  }
  const torch::Tensor w = skinning_weights.to(torch::kCPU).to(torch::kFloat32).contiguous();
  // Row-major [N, J] into Eigen's column-major matrix.
  Eigen::MatrixXf weights = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      w.data_ptr<float>(), w.size(0), w.size(1));
  return MakeLegRig(parents, joint_names, std::move(weights), {left_foot, right_foot});
}

absl::StatusOr<Vertices> BundleBody::ShapedVertices(const std::vector<float>& parameters,
                                                    const std::string& field) const {
  const int S = num_shape_components();
  if (S == 0 || !shape_directions.defined()) {
    return absl::InvalidArgumentError(
        field + ": this model's bundle carries no shape space; send vertices instead");
  }
  if (static_cast<int>(parameters.size()) > S) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": has ", parameters.size(),
                                                   " values; the body model has ", S, " shape components"));
  }
  for (size_t s = 0; s < parameters.size(); ++s) {
    const ShapeComponent& c = shape_components[s];
    if (!std::isfinite(parameters[s]) || parameters[s] < c.min_value || parameters[s] > c.max_value) {
      return absl::InvalidArgumentError(absl::StrFormat("%s[%d]: %g is outside the range of %s, [%g, %g]", field, s,
                                                        parameters[s], c.name, c.min_value, c.max_value));
    }
  }
  torch::Tensor v = template_vertices.to(torch::kCPU).to(torch::kFloat32).clone();
  if (!parameters.empty()) {
    torch::Tensor betas = torch::zeros({S}, torch::kFloat32);
    for (size_t s = 0; s < parameters.size(); ++s) betas[static_cast<int64_t>(s)] = parameters[s];
    v += torch::tensordot(betas, shape_directions.to(torch::kCPU), {0}, {0});
  }
  v = v.contiguous();
  Vertices out(v.size(0), 3);
  std::memcpy(out.data(), v.data_ptr<float>(), sizeof(float) * v.numel());
  return out;
}

Mesh BundleBody::TemplateMesh() const {
  Mesh mesh;
  torch::Tensor v = template_vertices.to(torch::kCPU).contiguous();
  torch::Tensor f = faces.to(torch::kCPU).to(torch::kInt32).contiguous();
  mesh.vertices = Eigen::Map<const Vertices>(v.data_ptr<float>(), v.size(0), 3);
  mesh.faces = Eigen::Map<const Faces>(f.data_ptr<int32_t>(), f.size(0), 3);
  return mesh;
}

torch::Tensor ShapeModel::Embed(const torch::Tensor& coefficients) {
  torch::NoGradGuard no_grad;
  return net->Encode((coefficients - mean) / std);
}

torch::Tensor ShapeModel::Decode(const torch::Tensor& z) { return net->Decode(z) * std + mean; }

absl::Status SaveShapeModel(ShapeModel& model, const std::string& path) {
  NpzArrays arrays;
  PutShapeModel(arrays, "", model);
  return WriteArrayFile(path, kShapeModelMagic, kShapeModelVersion, arrays);
}

namespace {

absl::StatusOr<ShapeModel> TakeShapeModel(const NpzArrays& arrays, const std::string& prefix,
                                          const std::string& source, const c10::Device& device) {
  SMD_ASSIGN_OR_RETURN(std::string meta_text, GetStringArray(arrays, prefix + "meta", source));
  SMD_ASSIGN_OR_RETURN(nlohmann::json meta, ParseJsonText(meta_text, source));
  ShapeModel m;
  SMD_ASSIGN_OR_RETURN(m.config, ParseShapeAutoencoderConfig(meta.value("config", nlohmann::json::object()).dump(),
                                                             source + " shape config"));
  m.body_model_id = meta.value("body_model_id", "");
  SMD_ASSIGN_OR_RETURN(m.topology_hash, ParseHex(meta, "topology_hash", source));
  SMD_ASSIGN_OR_RETURN(m.mean, GetTensor(arrays, prefix + "mean", source));
  SMD_ASSIGN_OR_RETURN(m.std, GetTensor(arrays, prefix + "std", source));
  SMD_RETURN_IF_ERROR(Expect(m.mean.sizes().equals({m.config.k, 3}) &&
                                 m.std.sizes().equals({m.config.k, 3}) &&
                                 m.mean.scalar_type() == torch::kFloat32 &&
                                 m.std.scalar_type() == torch::kFloat32,
                             source, "shape normalisation is not [k, 3] float32"));
  m.net = ShapeAutoencoder(m.config);
  SMD_RETURN_IF_ERROR(TakeModule(arrays, prefix + "net/", *m.net, source));
  m.net->to(device);
  m.net->eval();
  m.mean = m.mean.to(device);
  m.std = m.std.to(device);
  return m;
}

}  // namespace

absl::StatusOr<ShapeModel> LoadShapeModel(const std::string& path, const c10::Device& device) {
  SMD_ASSIGN_OR_RETURN(NpzArrays arrays, ReadModelArrays(path, kShapeModelMagic, kShapeModelVersion));
  return TakeShapeModel(arrays, "", path, device);
}

absl::Status SaveModelBundle(ModelBundle& b, const std::string& path) {
  NpzArrays arrays;
  nlohmann::json meta;
  meta["config"] = nlohmann::json::parse(StaeConfigToJson(b.config));
  meta["diffusion_steps"] = b.diffusion_steps;
  meta["noise_shift"] = b.noise_shift;
  meta["generation_defaults"] = {{"sampler", SamplerKindName(b.defaults.sampler.kind)},
                                 {"steps", b.defaults.sampler.steps},
                                 {"guidance_dynamic", b.defaults.guidance.dynamic},
                                 {"guidance_shape", b.defaults.guidance.shape}};
  meta["fps"] = b.fps;
  meta["action_names"] = b.action_names;
  meta["vocabulary"] = b.vocabulary.words();
  if (b.prompt_mapper != nullptr && !b.prompt_mapper->lemma_index().empty()) {
    meta["prompt_index"] = b.prompt_mapper->lemma_index();
  }
  meta["body_model_id"] = b.body.body_model_id;
  meta["body_model_hash"] = Hex(b.body.body_model_hash);
  meta["topology_hash"] = Hex(b.body.topology_hash);
  meta["parents"] = b.body.parents;
  meta["joint_names"] = b.body.joint_names;
  meta["left_foot"] = b.body.left_foot;
  meta["right_foot"] = b.body.right_foot;
  nlohmann::json components = nlohmann::json::array();
  for (const ShapeComponent& c : b.body.shape_components) {
    components.push_back({{"name", c.name}, {"description", c.description}, {"min", c.min_value},
                          {"max", c.max_value}});
  }
  meta["shape_components"] = components;
  meta["training"] = b.training.empty() ? nlohmann::json::object() : nlohmann::json::parse(b.training);
  arrays["meta"] = MakeStringArray(meta.dump(2));
  PutModule(arrays, "stae/", *b.stae);
  PutModule(arrays, "dynamic/", *b.dynamic);
  arrays["normalizer_mean"] = TensorToArray(b.normalizer.mean());
  arrays["normalizer_std"] = TensorToArray(b.normalizer.std());
  arrays["basis"] = TensorToArray(b.basis);
  arrays["template_vertices"] = TensorToArray(b.body.template_vertices);
  arrays["faces"] = TensorToArray(b.body.faces);
  arrays["joint_regressor"] = TensorToArray(b.body.joint_regressor);
  if (b.body.skinning_weights.defined()) {
    arrays["skinning_weights"] = TensorToArray(b.body.skinning_weights);
  }
  if (b.body.shape_directions.defined()) {
    arrays["shape_directions"] = TensorToArray(b.body.shape_directions);
  }
  if (b.external_text != nullptr) {
    const std::string& bytes = b.external_text->bytes();
    arrays["external_text_encoder"] = MakeStringArray(bytes);
  }
  PutShapeModel(arrays, "shape/", b.shape);
  return WriteArrayFile(path, kModelBundleMagic, kModelBundleVersion, arrays);
}

absl::StatusOr<ModelBundle> LoadModelBundle(const std::string& path, const c10::Device& device) {
  SMD_ASSIGN_OR_RETURN(NpzArrays arrays, ReadModelArrays(path, kModelBundleMagic, kModelBundleVersion));
  SMD_ASSIGN_OR_RETURN(std::string meta_text, GetStringArray(arrays, "meta", path));
  SMD_ASSIGN_OR_RETURN(nlohmann::json meta, ParseJsonText(meta_text, path));
  ModelBundle b;
  SMD_ASSIGN_OR_RETURN(b.config, ParseStaeConfig(meta.value("config", nlohmann::json::object()).dump(),
                                                 path + " config"));
  b.diffusion_steps = meta.value("diffusion_steps", 0);
  b.fps = meta.value("fps", 0.0);
  SMD_RETURN_IF_ERROR(Expect(b.diffusion_steps >= 1 && b.fps > 0, path,
                             "diffusion_steps and fps must be positive"));
  if (meta.contains("noise_shift")) {
    const nlohmann::json& shift = meta["noise_shift"];
    SMD_RETURN_IF_ERROR(Expect(shift.is_number(), path, absl::StrCat("noise_shift must be a number, got ", shift.dump())));
    b.noise_shift = shift.get<double>();
    // The schedule itself says which shifts make one; MotionGenerator relies on it.
    absl::Status schedule = NoiseSchedule::Cosine(b.diffusion_steps, b.noise_shift).status();
    SMD_RETURN_IF_ERROR(Expect(schedule.ok(), path, absl::StrCat("noise_shift: ", schedule.message())));
  }
  SMD_ASSIGN_OR_RETURN(b.defaults, ParseGenerationDefaults(meta, b.diffusion_steps, path));
  b.action_names = meta.value("action_names", std::vector<std::string>{});
  SMD_RETURN_IF_ERROR(Expect(static_cast<int>(b.action_names.size()) == b.config.num_actions,
                             path, absl::StrCat(b.action_names.size(), " action names for a model of ",
                                                b.config.num_actions, " actions")));
  SMD_ASSIGN_OR_RETURN(b.vocabulary, TextVocabulary::FromWords(
                                         meta.value("vocabulary", std::vector<std::string>{})));
  if (b.config.external_text_dim == 0) {
    absl::StatusOr<const WordNet*> wordnet = WordNet::Open();
    if (!wordnet.ok()) spdlog::warn("{}: prompts are not mapped through WordNet: {}", path, std::string(wordnet.status().message()));
    SMD_ASSIGN_OR_RETURN(b.prompt_mapper, MakePromptMapper(meta, b.vocabulary, wordnet.ok() ? *wordnet : nullptr, path));
  }
  b.body.body_model_id = meta.value("body_model_id", "");
  SMD_ASSIGN_OR_RETURN(b.body.body_model_hash, ParseHex(meta, "body_model_hash", path));
  SMD_ASSIGN_OR_RETURN(b.body.topology_hash, ParseHex(meta, "topology_hash", path));
  b.body.parents = meta.value("parents", std::vector<int>{});
  b.body.joint_names = meta.value("joint_names", std::vector<std::string>{});
  b.body.left_foot = meta.value("left_foot", std::vector<int>{});
  b.body.right_foot = meta.value("right_foot", std::vector<int>{});
  if (meta.contains("training")) b.training = meta["training"].dump(2);
  for (const nlohmann::json& c : meta.value("shape_components", nlohmann::json::array())) {
    b.body.shape_components.push_back({c.value("name", ""), c.value("description", ""),
                                       c.value("min", -2.0f), c.value("max", 2.0f)});
  }

  b.stae = Stae(b.config);
  b.dynamic = DynamicEncoder(b.config, b.vocabulary.size());
  SMD_RETURN_IF_ERROR(TakeModule(arrays, "stae/", *b.stae, path));
  SMD_RETURN_IF_ERROR(TakeModule(arrays, "dynamic/", *b.dynamic, path));
  SMD_ASSIGN_OR_RETURN(torch::Tensor mean, GetFloatTensor(arrays, "normalizer_mean", path));
  SMD_ASSIGN_OR_RETURN(torch::Tensor std, GetFloatTensor(arrays, "normalizer_std", path));
  SMD_ASSIGN_OR_RETURN(b.normalizer, Normalizer::FromTensors(mean, std));
  SMD_RETURN_IF_ERROR(Expect(b.normalizer.k() == b.config.k, path,
                             "normalisation statistics do not have the model's k"));
  SMD_ASSIGN_OR_RETURN(b.basis, GetFloatTensor(arrays, "basis", path));
  SMD_ASSIGN_OR_RETURN(b.body.template_vertices, GetFloatTensor(arrays, "template_vertices", path));
  SMD_ASSIGN_OR_RETURN(b.body.faces, GetTensor(arrays, "faces", path));
  SMD_ASSIGN_OR_RETURN(b.body.joint_regressor, GetFloatTensor(arrays, "joint_regressor", path));
  SMD_RETURN_IF_ERROR(Expect(b.body.template_vertices.dim() == 2 && b.body.template_vertices.size(1) == 3,
                             path, "the template vertices are not [N, 3]"));
  const int64_t N = b.body.template_vertices.size(0);
  SMD_RETURN_IF_ERROR(Expect(b.body.faces.scalar_type() == torch::kInt64 && b.body.faces.dim() == 2 &&
                                 b.body.faces.size(1) == 3,
                             path, "the faces are not [M, 3] int64"));
  SMD_RETURN_IF_ERROR(Expect(b.body.faces.numel() == 0 ||
                                 (b.body.faces.min().item<int64_t>() >= 0 && b.body.faces.max().item<int64_t>() < N),
                             path, absl::StrCat("a face's vertex index is outside [0, ", N, ")")));
  SMD_RETURN_IF_ERROR(Expect(b.basis.dim() == 2 && b.basis.size(0) == N &&
                                 b.basis.size(1) == b.config.k,
                             path, absl::StrCat("the basis is not [", N, ", ", b.config.k, "]")));
  SMD_RETURN_IF_ERROR(Expect(b.body.joint_regressor.dim() == 2 &&
                                 b.body.joint_regressor.size(1) == N &&
                                 b.body.joint_regressor.size(0) ==
                                     static_cast<int64_t>(b.body.parents.size()),
                             path, "the joint regressor does not match the skeleton and mesh"));
  if (arrays.count("skinning_weights") > 0) {
    SMD_ASSIGN_OR_RETURN(torch::Tensor weights, GetFloatTensor(arrays, "skinning_weights", path));
    const int64_t J = static_cast<int64_t>(b.body.parents.size());
    SMD_RETURN_IF_ERROR(Expect(N > 0 && weights.dim() == 2 && weights.size(0) == N && weights.size(1) == J,
                               path, absl::StrCat("the skinning weights are not [", N, ", ", J, "]")));
    const bool normalised = (weights.min().item<float>() >= 0) &&
                            (weights.sum(1) - 1).abs().max().item<float>() < 1e-3f;
    SMD_RETURN_IF_ERROR(Expect(normalised, path,
                               "the skinning weights are negative or do not sum to 1 per vertex"));
    b.body.skinning_weights = weights;
  }
  if (!b.body.shape_components.empty()) {
    SMD_RETURN_IF_ERROR(Expect(arrays.count("shape_directions") > 0, path,
                               "shape components are listed but their directions are missing"));
    SMD_ASSIGN_OR_RETURN(torch::Tensor directions, GetFloatTensor(arrays, "shape_directions", path));
    SMD_RETURN_IF_ERROR(Expect(directions.dim() == 3 &&
                                   directions.size(0) == b.body.num_shape_components() &&
                                   directions.size(1) == N && directions.size(2) == 3,
                               path, absl::StrCat("the shape directions are not [",
                                                  b.body.num_shape_components(), ", ", N, ", 3]")));
    b.body.shape_directions = directions;
  }
  for (const std::vector<int>* foot : {&b.body.left_foot, &b.body.right_foot}) {
    for (int v : *foot) {
      SMD_RETURN_IF_ERROR(Expect(v >= 0 && v < N, path, "a foot vertex index is out of range"));
    }
  }
  const uint64_t faces_hash = TopologyHash(b.body.TemplateMesh().faces, static_cast<int>(N));
  SMD_RETURN_IF_ERROR(Expect(faces_hash == b.body.topology_hash, path,
                             absl::StrCat("its faces hash to ", Hex(faces_hash),
                                          " but the bundle claims topology ",
                                          Hex(b.body.topology_hash))));

  if (b.config.external_text_dim > 0) {
    SMD_ASSIGN_OR_RETURN(std::string bytes, GetStringArray(arrays, "external_text_encoder", path));
    SMD_ASSIGN_OR_RETURN(TorchScriptTextEncoder encoder,
                         TorchScriptTextEncoder::FromBytes(bytes, path + " (external text encoder)", device));
    SMD_RETURN_IF_ERROR(Expect(encoder.dim() == b.config.external_text_dim, path,
                               "the external text encoder's width does not match the config"));
    b.external_text = std::make_shared<TorchScriptTextEncoder>(std::move(encoder));
  }
  SMD_ASSIGN_OR_RETURN(b.shape, TakeShapeModel(arrays, "shape/", path + " (shape model)", device));
  SMD_RETURN_IF_ERROR(Expect(b.shape.topology_hash == b.body.topology_hash &&
                                 b.shape.config.k == b.config.k &&
                                 b.shape.config.latent == b.config.shape_dim,
                             path, "the shape model was made for another body, k or width"));

  b.stae->to(device);
  b.dynamic->to(device);
  b.stae->eval();
  b.dynamic->eval();
  b.normalizer = b.normalizer.To(device);
  b.basis = b.basis.to(device);
  return b;
}

absl::Status CheckBundleTopology(const ModelBundle& bundle, const Mesh& mesh) {
  const uint64_t hash = TopologyHash(mesh.faces, static_cast<int>(mesh.vertices.rows()));
  if (mesh.vertices.rows() == bundle.body.num_vertices() && hash == bundle.body.topology_hash) {
    return absl::OkStatus();
  }
  return absl::FailedPreconditionError(absl::StrCat(
      "the mesh (", mesh.vertices.rows(), " vertices, topology ", Hex(hash),
      ") is not the model's body \"", bundle.body.body_model_id, "\" (",
      bundle.body.num_vertices(), " vertices, topology ", Hex(bundle.body.topology_hash), ")"));
}

absl::StatusOr<int> FindAction(const ModelBundle& bundle, absl::string_view name) {
  for (size_t i = 0; i < bundle.action_names.size(); ++i) {
    if (bundle.action_names[i] == name) return static_cast<int>(i);
  }
  return absl::InvalidArgumentError(absl::StrCat("unknown action \"", name,
                                                 "\"; the model knows ",
                                                 absl::StrJoin(bundle.action_names, ", ")));
}

}  // namespace smd
