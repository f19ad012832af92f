#include "core/eval/evaluator_file.h"

#include <algorithm>
#include <cstring>

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "core/model/module_arrays.h"
#include "core/util/array_file.h"
#include "core/util/json_fields.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

void BindEvaluatorConfig(JsonFields& f, EvaluatorConfig* c) {
  f.Int("feature_dim", &c->feature_dim).Int("movement_width", &c->movement_width);
  f.Int("motion_hidden", &c->motion_hidden).Int("word_dim", &c->word_dim);
  f.Int("text_hidden", &c->text_hidden).Int("embedding", &c->embedding);
  f.Int("max_words", &c->max_words).Int("vocabulary_size", &c->vocabulary_size);
  f.Int("num_actions", &c->num_actions);
}

absl::Status ValidateConfig(const EvaluatorConfig& c, const std::string& source) {
  for (auto [name, value] : {std::pair{"movement_width", c.movement_width}, {"motion_hidden", c.motion_hidden},
                             {"word_dim", c.word_dim}, {"text_hidden", c.text_hidden},
                             {"embedding", c.embedding}, {"max_words", c.max_words},
                             {"num_actions", c.num_actions}}) {
    if (value < 1 || value > (1 << 16)) {
      return absl::InvalidArgumentError(absl::StrCat(source, ": config ", name, " = ", value, " is outside [1, 65536]"));
    }
  }
  if (c.feature_dim != kMotionFeatureWidth) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": config feature_dim = ", c.feature_dim,
                                                   "; the motion features have ", kMotionFeatureWidth));
  }
  if (c.vocabulary_size < 2 || c.vocabulary_size > (1 << 24)) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": config vocabulary_size = ", c.vocabulary_size,
                                                   " is outside [2, 2^24]"));
  }
  return absl::OkStatus();
}

absl::Status Expect(bool ok, const std::string& source, const std::string& what) {
  return ok ? absl::OkStatus() : absl::DataLossError(absl::StrCat(source, ": ", what));
}

}  // namespace

torch::Tensor MotionEvaluator::EmbedMotions(const torch::Tensor& features, const torch::Tensor& lengths) {
  torch::NoGradGuard no_grad;
  return motion->Embed(movement->Encode(Normalize(features, lengths)), MovementLengths(lengths));
}

torch::Tensor MotionEvaluator::EmbedFeatureRows(const std::vector<FeatureRows>& motions, int batch) {
  std::vector<torch::Tensor> out;
  for (size_t first = 0; first < motions.size(); first += static_cast<size_t>(batch)) {
    const size_t last = std::min(motions.size(), first + static_cast<size_t>(batch));
    int64_t longest = 0;
    std::vector<int64_t> lengths;
    for (size_t i = first; i < last; ++i) {
      lengths.push_back(motions[i].rows() / kMovementStride * kMovementStride);
      longest = std::max(longest, lengths.back());
    }
    torch::Tensor features = torch::zeros({static_cast<int64_t>(last - first), longest, kMotionFeatureWidth});
    for (size_t i = first; i < last; ++i) {
      std::memcpy(features[static_cast<int64_t>(i - first)].data_ptr<float>(), motions[i].data(),
                  sizeof(float) * lengths[i - first] * kMotionFeatureWidth);
    }
    out.push_back(EmbedMotions(features, torch::tensor(lengths, torch::kInt64)));
  }
  if (out.empty()) return torch::zeros({0, config.embedding}, torch::TensorOptions().device(device()));
  return torch::cat(out);
}

torch::Tensor MotionEvaluator::Classify(const torch::Tensor& embeddings) {
  torch::NoGradGuard no_grad;
  return classifier->Logits(embeddings.to(device())).argmax(1);
}

torch::Tensor MotionEvaluator::Normalize(const torch::Tensor& features, const torch::Tensor& lengths) const {
  const torch::Tensor l = lengths.to(device());
  const torch::Tensor valid = (torch::arange(features.size(1), l.options()).unsqueeze(0) < l.unsqueeze(1)).unsqueeze(2);
  return ((features.to(device()) - feature_mean) / feature_std) * valid;
}

torch::Tensor MotionEvaluator::Tokens(const std::vector<std::string>& texts) const {
  torch::Tensor tokens = torch::zeros({static_cast<int64_t>(texts.size()), config.max_words}, torch::kInt64);
  for (size_t i = 0; i < texts.size(); ++i) {
    const std::vector<int64_t> ids = vocabulary.Encode(texts[i], config.max_words);
    for (size_t j = 0; j < ids.size(); ++j) tokens[static_cast<int64_t>(i)][static_cast<int64_t>(j)] = ids[j];
  }
  return tokens.to(device());
}

torch::Tensor MotionEvaluator::EmbedTexts(const std::vector<std::string>& texts) {
  torch::NoGradGuard no_grad;
  return text->Embed(Tokens(texts));
}

c10::Device MotionEvaluator::device() const { return feature_mean.device(); }

absl::StatusOr<MotionEvaluator> NewMotionEvaluator(const EvaluatorConfig& config, TextVocabulary vocabulary,
                                                   std::vector<std::string> action_names,
                                                   const FeatureSkeleton& skeleton, const c10::Device& device) {
  const std::string source = "evaluator";
  SMD_RETURN_IF_ERROR(ValidateConfig(config, source));
  if (vocabulary.size() != config.vocabulary_size || static_cast<int>(action_names.size()) != config.num_actions) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": ", vocabulary.size(), " vocabulary ids and ",
                                                   action_names.size(), " actions for a config of ",
                                                   config.vocabulary_size, " and ", config.num_actions));
  }
  MotionEvaluator e;
  e.config = config;
  e.vocabulary = std::move(vocabulary);
  e.action_names = std::move(action_names);
  e.skeleton = skeleton;
  e.feature_mean = torch::zeros({config.feature_dim}, torch::TensorOptions().device(device));
  e.feature_std = torch::ones({config.feature_dim}, torch::TensorOptions().device(device));
  e.movement = MovementEncoder(config);
  e.motion = MotionEncoder(config);
  e.text = TextEncoder(config);
  e.classifier = ActionClassifier(config);
  for (torch::nn::Module* m : std::vector<torch::nn::Module*>{e.movement.get(), e.motion.get(), e.text.get(),
                                                             e.classifier.get()}) {
    m->to(device);
  }
  e.training = "{}";
  return e;
}

Embeddings ToEmbeddings(const torch::Tensor& embeddings) {
  const torch::Tensor z = embeddings.detach().to(torch::kCPU).to(torch::kFloat64).contiguous();
  return Eigen::Map<const Embeddings>(z.data_ptr<double>(), z.size(0), z.size(1));
}

absl::Status SaveMotionEvaluator(MotionEvaluator& e, const std::string& path) {
  nlohmann::json meta;
  JsonFields fields;
  BindEvaluatorConfig(fields, &e.config);
  meta["config"] = fields.Write();
  meta["vocabulary"] = e.vocabulary.words();
  meta["action_names"] = e.action_names;
  nlohmann::json training = nlohmann::json::parse(e.training, nullptr, /*allow_exceptions=*/false);
  meta["training"] = training.is_object() ? training : nlohmann::json::object();
  NpzArrays arrays;
  arrays["meta"] = MakeStringArray(meta.dump(2));
  arrays["feature_mean"] = TensorToArray(e.feature_mean);
  arrays["feature_std"] = TensorToArray(e.feature_std);
  arrays["skeleton_rest"] = MakeNpyArray({kFeatureJoints, 3}, e.skeleton.rest.data());
  PutModule(arrays, "movement/", *e.movement);
  PutModule(arrays, "motion/", *e.motion);
  PutModule(arrays, "text/", *e.text);
  PutModule(arrays, "classifier/", *e.classifier);
  return WriteArrayFile(path, kEvaluatorMagic, kEvaluatorVersion, arrays);
}

absl::StatusOr<MotionEvaluator> LoadMotionEvaluator(const std::string& path, const c10::Device& device) {
  SMD_ASSIGN_OR_RETURN(NpzArrays arrays, ReadArrayFile(path, kEvaluatorMagic, kEvaluatorVersion));
  SMD_ASSIGN_OR_RETURN(std::string meta_text, GetStringArray(arrays, "meta", path));
  absl::StatusOr<nlohmann::json> meta = ParseJsonText(meta_text, path);
  if (!meta.ok() || !meta->is_object()) return absl::DataLossError(absl::StrCat(path, ": the metadata is not a JSON object"));
  EvaluatorConfig config;
  JsonFields fields;
  BindEvaluatorConfig(fields, &config);
  if (absl::Status s = fields.Read(meta->value("config", nlohmann::json::object()), path + " config"); !s.ok()) {
    return absl::DataLossError(s.message());
  }
  if (absl::Status s = ValidateConfig(config, path); !s.ok()) return absl::DataLossError(s.message());
  const nlohmann::json& words = (*meta)["vocabulary"];
  const nlohmann::json& actions = (*meta)["action_names"];
  SMD_RETURN_IF_ERROR(Expect(words.is_array() && actions.is_array(), path, "the vocabulary or the action names are missing"));
  std::vector<std::string> word_list, action_list;
  for (const nlohmann::json* list : {&words, &actions}) {
    for (const nlohmann::json& w : *list) {
      SMD_RETURN_IF_ERROR(Expect(w.is_string(), path, "a vocabulary word or action name is not a string"));
      (list == &words ? word_list : action_list).push_back(w.get<std::string>());
    }
  }
  absl::StatusOr<TextVocabulary> vocabulary = TextVocabulary::FromWords(std::move(word_list));
  if (!vocabulary.ok()) return absl::DataLossError(absl::StrCat(path, ": ", vocabulary.status().message()));

  SMD_ASSIGN_OR_RETURN(torch::Tensor rest, GetTensor(arrays, "skeleton_rest", path));
  SMD_RETURN_IF_ERROR(Expect(rest.scalar_type() == torch::kFloat32 && rest.sizes().equals({kFeatureJoints, 3}) &&
                                 torch::isfinite(rest).all().item<bool>(),
                             path, "the skeleton's rest joints are not [22, 3] finite float32"));
  FeatureSkeleton skeleton;
  std::memcpy(skeleton.rest.data(), rest.contiguous().data_ptr<float>(), sizeof(float) * 3 * kFeatureJoints);
  absl::StatusOr<MotionEvaluator> built =
      NewMotionEvaluator(config, *std::move(vocabulary), std::move(action_list), skeleton, c10::Device(c10::kCPU));
  if (!built.ok()) return absl::DataLossError(absl::StrCat(path, ": ", built.status().message()));
  MotionEvaluator e = *std::move(built);
  if (meta->contains("training")) e.training = (*meta)["training"].dump(2);

  SMD_ASSIGN_OR_RETURN(e.feature_mean, GetTensor(arrays, "feature_mean", path));
  SMD_ASSIGN_OR_RETURN(e.feature_std, GetTensor(arrays, "feature_std", path));
  for (const torch::Tensor* t : {&e.feature_mean, &e.feature_std}) {
    SMD_RETURN_IF_ERROR(Expect(t->scalar_type() == torch::kFloat32 && t->sizes().equals({config.feature_dim}) &&
                                   torch::isfinite(*t).all().item<bool>(),
                               path, absl::StrCat("the feature statistics are not [", config.feature_dim,
                                                  "] finite float32")));
  }
  SMD_RETURN_IF_ERROR(Expect(e.feature_std.min().item<float>() > 0, path, "a feature's std is not positive"));
  SMD_RETURN_IF_ERROR(TakeModule(arrays, "movement/", *e.movement, path));
  SMD_RETURN_IF_ERROR(TakeModule(arrays, "motion/", *e.motion, path));
  SMD_RETURN_IF_ERROR(TakeModule(arrays, "text/", *e.text, path));
  SMD_RETURN_IF_ERROR(TakeModule(arrays, "classifier/", *e.classifier, path));
  for (torch::nn::Module* m : std::vector<torch::nn::Module*>{e.movement.get(), e.motion.get(), e.text.get(),
                                                             e.classifier.get()}) {
    m->to(device);
    m->eval();
  }
  e.feature_mean = e.feature_mean.to(device);
  e.feature_std = e.feature_std.to(device);
  return e;
}

}  // namespace smd
