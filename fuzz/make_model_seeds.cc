// Writes the seed inputs of the model-bundle and request fuzzers into OUT/<target>/:
//
//   build-fuzz/fuzz/make_model_seeds OUT_DIR
//
// evaluator: a tiny untrained motion evaluator, likewise.
// model_bundle: a tiny untrained bundle and shape model on the synthetic 162-vertex test
// body (tests/testing/synthetic_body.h), as payloads and whole files behind the fuzzer's mode byte
// (model_bundle_fuzzer.cc). generate_request: GenerateMotionRequest bytes of the kinds
// clients send (a body by shape parameters, text or action, seconds or frames, outputs).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/eval/evaluator_file.h"
#include "core/model/model_bundle.h"
#include "core/spectral/spectral_basis.h"
#include "core/spectral/tensor_transform.h"
#include "smd/v1/smd.pb.h"
#include "tests/testing/synthetic_body.h"

namespace {

std::string out_dir;

void Write(const std::string& target, const std::string& name, const std::string& bytes) {
  const std::filesystem::path dir = std::filesystem::path(out_dir) / target;
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The file as both fuzzer modes: `shape_bit` | 1 with the payload (header and CRC
// stripped), `shape_bit` with the whole file.
void WriteModelSeeds(const std::string& name, const std::string& path, char shape_bit) {
  const std::string file = ReadAll(path);
  const size_t header = 8 + 4 + 8;
  Write("model_bundle", name + ".payload", std::string(1, shape_bit | 1) +
                                                file.substr(header, file.size() - header - 4));
  Write("model_bundle", name + ".file", std::string(1, shape_bit) + file);
}

int Fail(const absl::Status& s) {
  std::fprintf(stderr, "make_model_seeds: %s\n", std::string(s.message()).c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_model_seeds OUT_DIR\n");
    return 2;
  }
  out_dir = argv[1];
  torch::manual_seed(1);

  // The model tests' tiny config (tests/model/model_test.cc: TinyConfig).
  smd::StaeConfig c;
  c.k = 8;
  c.latent = 16;
  c.heads = 2;
  c.layers = 1;
  c.feedforward = 16;
  c.max_frames = 16;
  c.codec = {4, 4, 4, 4, 3};
  c.shape_dim = 8;
  c.num_actions = 2;
  c.text_width = 8;
  c.text_layers = 1;
  c.text_heads = 2;
  c.text_max_tokens = 8;
  const smd::BodyModel body = smd::testing::MakeSyntheticBody({.subdivisions = 1});
  smd::ModelBundle b;
  b.config = c;
  b.diffusion_steps = 100;
  b.action_names = {"walk", "run"};
  b.vocabulary = smd::TextVocabulary::Build({"a person walks forward", "a person runs"});
  b.stae = smd::Stae(c);
  b.dynamic = smd::DynamicEncoder(c, b.vocabulary.size());
  b.normalizer = *smd::Normalizer::FromTensors(torch::zeros({c.k + 2, 3}), torch::ones({c.k + 2, 3}));
  b.shape.config.k = c.k;
  b.shape.config.latent = c.shape_dim;
  b.shape.config.codec = c.codec;
  b.shape.net = smd::ShapeAutoencoder(b.shape.config);
  b.shape.mean = torch::zeros({c.k, 3});
  b.shape.std = torch::ones({c.k, 3});
  b.body = smd::BundleBody::FromBodyModel(body);
  b.shape.topology_hash = b.body.topology_hash;
  b.shape.body_model_id = body.id;
  absl::StatusOr<smd::SpectralBasis> basis = smd::ComputeSpectralBasis(body.TemplateMesh(), {.k = c.k});
  if (!basis.ok()) return Fail(basis.status());
  absl::StatusOr<at::Tensor> u = smd::BasisTensor(*basis, torch::kCPU);
  if (!u.ok()) return Fail(u.status());
  b.basis = *u;

  const std::string tmp = std::filesystem::temp_directory_path() / "smd-make-model-seeds";
  if (absl::Status s = smd::SaveModelBundle(b, tmp + ".smdmodel"); !s.ok()) return Fail(s);
  if (absl::Status s = smd::SaveShapeModel(b.shape, tmp + ".smdshape"); !s.ok()) return Fail(s);
  absl::StatusOr<smd::ModelBundle> back = smd::LoadModelBundle(tmp + ".smdmodel", torch::kCPU);
  if (!back.ok()) return Fail(back.status());  // a seed that does not load would be useless
  WriteModelSeeds("tiny.smdmodel", tmp + ".smdmodel", 0);
  WriteModelSeeds("tiny.smdshape", tmp + ".smdshape", 2);
  std::filesystem::remove(tmp + ".smdmodel");
  std::filesystem::remove(tmp + ".smdshape");

  // A tiny untrained evaluator, as both fuzzer modes (evaluator_fuzzer.cc).
  smd::EvaluatorConfig ec;
  ec.movement_width = 8;
  ec.motion_hidden = 8;
  ec.word_dim = 4;
  ec.text_hidden = 8;
  ec.embedding = 8;
  ec.max_words = 8;
  smd::TextVocabulary words = smd::TextVocabulary::Build({"a person walks forward", "a person runs"});
  ec.vocabulary_size = static_cast<int>(words.size());
  ec.num_actions = 2;
  smd::FeatureRows rest(smd::kFeatureJoints, 3);
  for (int j = 0; j < smd::kFeatureJoints; ++j) rest.row(j) << 0.01f * j, 1.0f - 0.04f * j, 0.02f * (j % 3);
  absl::StatusOr<smd::FeatureSkeleton> skeleton = smd::MakeFeatureSkeleton(smd::FeatureSkeletonParents(), rest);
  if (!skeleton.ok()) return Fail(skeleton.status());
  absl::StatusOr<smd::MotionEvaluator> evaluator =
      smd::NewMotionEvaluator(ec, std::move(words), {"walk", "run"}, *skeleton, torch::kCPU);
  if (!evaluator.ok()) return Fail(evaluator.status());
  if (absl::Status s = smd::SaveMotionEvaluator(*evaluator, tmp + ".smdeval"); !s.ok()) return Fail(s);
  if (absl::StatusOr<smd::MotionEvaluator> e = smd::LoadMotionEvaluator(tmp + ".smdeval", torch::kCPU); !e.ok()) {
    return Fail(e.status());
  }
  {
    const std::string file = ReadAll(tmp + ".smdeval");
    const size_t header = 8 + 4 + 8;
    Write("evaluator", "tiny.smdeval.payload", std::string(1, 1) + file.substr(header, file.size() - header - 4));
    Write("evaluator", "tiny.smdeval.file", std::string(1, 0) + file);
  }
  std::filesystem::remove(tmp + ".smdeval");

  smd::v1::GenerateMotionRequest walk;
  walk.set_request_id("walk-1");
  walk.mutable_body()->mutable_shape()->add_values(0.5f);
  walk.mutable_body()->mutable_shape()->add_values(-1.0f);
  walk.set_text("a person walks forward");
  walk.set_seconds(4);
  walk.mutable_outputs()->set_vertices(true);
  walk.mutable_outputs()->set_joints(true);
  Write("generate_request", "walk-shape-text.pb", walk.SerializeAsString());

  smd::v1::GenerateMotionRequest jump;
  jump.mutable_body()->mutable_shape();
  jump.set_action("jump");
  jump.set_frames(80);
  jump.set_fps(20);
  jump.set_sampler(smd::v1::SAMPLER_DDPM);
  jump.set_steps(100);
  jump.set_seed(7);
  jump.set_guidance_dynamic(2.5f);
  jump.set_guidance_shape(0.5f);
  jump.mutable_outputs()->set_coefficients(true);
  jump.set_coefficient_count(64);
  jump.set_frames_per_chunk(10);
  jump.set_preview_every(5);
  jump.set_preview_coefficients(8);
  Write("generate_request", "jump-action-all-fields.pb", jump.SerializeAsString());

  smd::v1::GenerateMotionRequest vertices;  // N x 3 float32 of the default model's body
  vertices.set_text("a person runs in a circle");
  vertices.set_frames(40);
  vertices.mutable_outputs()->set_vertices(true);
  vertices.mutable_outputs()->set_vertex_format(smd::v1::VERTEX_FORMAT_FLOAT16);
  Write("generate_request", "text-no-body.pb", vertices.SerializeAsString());
  return 0;
}
