#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/geometry/primitives.h"
#include "core/model/dynamic_encoder.h"
#include "core/model/model_bundle.h"
#include "core/model/module_arrays.h"
#include "core/model/motion_generator.h"
#include "core/model/stae.h"
#include "core/model/text_vocabulary.h"
#include "core/spectral/tensor_transform.h"
#include "core/util/array_file.h"
#include "core/util/byte_io.h"
#include "core/util/checksum.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"
#include "tests/testing/fuzz_corpus.h"
#include "tests/testing/procedural_bodies.h"
#include "tests/testing/wordnet.h"

namespace smd {
namespace {

StaeConfig TinyConfig() {
  StaeConfig c;
  c.k = 8;
  c.latent = 32;
  c.heads = 4;
  c.layers = 2;
  c.feedforward = 64;
  c.dropout = 0.1f;
  c.max_frames = 16;
  c.codec = {8, 8, 8, 4, 3};
  c.shape_dim = 16;
  c.num_actions = 3;
  c.text_width = 16;
  c.text_layers = 1;
  c.text_heads = 2;
  c.text_max_tokens = 8;
  return c;
}

StaeInput RandomInput(const StaeConfig& c, int B, int F) {
  StaeInput in;
  in.x_t = torch::randn({B, F, c.k + 2, 3});
  in.t = torch::randint(1, 1000, {B}, torch::kInt64);
  in.frame_mask = torch::ones({B, F}, torch::kBool);
  in.dynamic = torch::randn({B, c.latent});
  in.keep_dynamic = torch::ones({B}, torch::kBool);
  in.shape = torch::randn({B, c.shape_dim});
  in.keep_shape = torch::ones({B}, torch::kBool);
  return in;
}

TEST(Stae, ForwardShape) {
  torch::manual_seed(0);
  StaeConfig c = TinyConfig();
  Stae stae(c);
  torch::Tensor out = stae->forward(RandomInput(c, 3, 11));
  EXPECT_EQ(out.sizes(), torch::IntArrayRef({3, 11, c.k + 2, 3}));
  EXPECT_TRUE(out.isfinite().all().item<bool>());
}

// With root_path a frame's root rows have their own embedding and head, which a model
// without it (every bundle before it) lacks; the head starts at zero, so the root rows of
// a new model's prediction start as the spectral decoder's alone.
TEST(Stae, RootPathGivesTheRootRowsTheirOwnEmbeddingAndHead) {
  torch::manual_seed(3);
  StaeConfig c = TinyConfig();
  std::set<std::string> plain_names, rooted_names;
  for (const auto& p : Stae(c)->named_parameters()) plain_names.insert(p.key());
  c.root_path = true;
  Stae stae(c);
  for (const auto& p : stae->named_parameters()) rooted_names.insert(p.key());
  for (const char* name : {"root_in.weight", "root_in.bias", "root_out.weight", "root_out.bias"}) {
    EXPECT_EQ(plain_names.count(name), 0u) << name;
    EXPECT_EQ(rooted_names.count(name), 1u) << name;
  }
  EXPECT_EQ(rooted_names.size(), plain_names.size() + 4);
  for (const auto& p : stae->named_parameters()) {
    if (p.key().rfind("root_out.", 0) == 0) {
      EXPECT_EQ(p.value().abs().max().item<float>(), 0.0f) << p.key();
    }
  }
}

TEST(Stae, RefusesTooManyFramesOrRows) {
  StaeConfig c = TinyConfig();
  Stae stae(c);
  EXPECT_THROW(stae->forward(RandomInput(c, 1, c.max_frames + 1)), c10::Error);
  StaeConfig other = c;
  other.k = 9;
  EXPECT_THROW(stae->forward(RandomInput(other, 1, 4)), c10::Error);
}

TEST(Stae, PaddedFramesDoNotChangeValidFrames) {
  torch::manual_seed(1);
  StaeConfig c = TinyConfig();
  Stae stae(c);
  stae->eval();
  torch::NoGradGuard no_grad;
  StaeInput short_in = RandomInput(c, 1, 9);
  StaeInput padded = short_in;
  padded.x_t = torch::cat({short_in.x_t, 100 * torch::randn({1, 5, c.k + 2, 3})}, 1);
  padded.frame_mask = torch::cat({short_in.frame_mask, torch::zeros({1, 5}, torch::kBool)}, 1);
  torch::Tensor a = stae->forward(short_in);
  torch::Tensor b = stae->forward(padded).slice(1, 0, 9);
  EXPECT_TRUE(torch::allclose(a, b, 1e-4, 1e-5)) << (a - b).abs().max().item<float>();
}

TEST(Stae, MaskedConditionsUseTheNullEmbedding) {
  torch::manual_seed(2);
  StaeConfig c = TinyConfig();
  Stae stae(c);
  stae->eval();
  torch::NoGradGuard no_grad;
  StaeInput in = RandomInput(c, 1, 6);
  in.keep_dynamic.fill_(false);
  in.keep_shape.fill_(false);
  StaeInput other = in;
  other.dynamic = torch::randn_like(in.dynamic);
  other.shape = torch::randn_like(in.shape);
  // Masked conditions are ignored, whatever their value.
  EXPECT_TRUE(torch::allclose(stae->forward(in), stae->forward(other)));
  other.keep_dynamic.fill_(true);
  EXPECT_FALSE(torch::allclose(stae->forward(in), stae->forward(other)));
}

TEST(TextVocabulary, BuildsDeterministicallyWithUnknownWords) {
  TextVocabulary v = TextVocabulary::Build({"A person walks forward.", "a person runs", "walks"});
  EXPECT_EQ(v.size(), 2 + 5);
  EXPECT_EQ(v.words()[0], "a");  // most frequent first, then alphabetical
  std::vector<int64_t> ids = v.Encode("A PERSON dances", 8);
  ASSERT_EQ(ids.size(), 3u);
  EXPECT_EQ(ids[2], TextVocabulary::kUnknown);
  EXPECT_EQ(v.CountUnknown("a person dances wildly"), 2);
  EXPECT_EQ(v.Encode("", 8), std::vector<int64_t>({TextVocabulary::kUnknown}));
  EXPECT_EQ(v.Encode("a a a a a", 3).size(), 3u);
  EXPECT_EQ(TokenizeCaption("he's   jumping-jacks!"),
            std::vector<std::string>({"he's", "jumping", "jacks"}));
  EXPECT_FALSE(TextVocabulary::FromWords({"a", "a"}).ok());
}

TEST(DynamicEncoder, TextEmbeddingIgnoresPadding) {
  torch::manual_seed(3);
  StaeConfig c = TinyConfig();
  DynamicEncoder enc(c, 20);
  enc->eval();
  torch::NoGradGuard no_grad;
  torch::Tensor alone = enc->EncodeTokens(torch::tensor({{5, 6, 7}}, torch::kInt64));
  torch::Tensor batch = enc->EncodeTokens(torch::tensor({{5, 6, 7, 0, 0}, {8, 9, 10, 11, 12}}, torch::kInt64));
  EXPECT_TRUE(torch::allclose(alone[0], batch[0], 1e-4, 1e-5));
  EXPECT_EQ(enc->EncodeActions(torch::tensor({0, 2}, torch::kInt64)).sizes(),
            torch::IntArrayRef({2, c.latent}));
}

// A bundle with untrained weights on the small procedural body: enough to test the
// plumbing (guidance rows, save and load, checks).
ModelBundle TinyBundle(bool root_path = false) {
  const BodyModel& body = testing::SharedProceduralBody(2000);
  StaeConfig c = TinyConfig();
  c.root_path = root_path;
  ModelBundle b;
  b.config = c;
  b.diffusion_steps = 100;
  b.fps = 20;
  b.action_names = {"walk", "run", "jump"};
  b.vocabulary = TextVocabulary::Build({"a person walks forward", "a person runs"});
  b.stae = Stae(c);
  b.dynamic = DynamicEncoder(c, b.vocabulary.size());
  b.stae->eval();
  b.dynamic->eval();
  b.normalizer = *Normalizer::FromTensors(torch::zeros({c.k + 2, 3}), torch::ones({c.k + 2, 3}));
  b.shape.config.k = c.k;
  b.shape.config.latent = c.shape_dim;
  b.shape.config.codec = c.codec;
  b.shape.net = ShapeAutoencoder(b.shape.config);
  b.shape.net->eval();
  b.shape.mean = torch::zeros({c.k, 3});
  b.shape.std = torch::ones({c.k, 3});
  b.body = BundleBody::FromBodyModel(body);
  b.shape.topology_hash = b.body.topology_hash;
  b.shape.body_model_id = body.id;
  absl::StatusOr<SpectralBasis> basis = ComputeSpectralBasis(body.TemplateMesh(), {.k = c.k});
  EXPECT_TRUE(basis.ok());
  b.basis = *BasisTensor(*basis, torch::kCPU);
  return b;
}

TEST(MotionGenerator, GuidanceZeroIsUnconditionalAndOneZeroIsDynamicOnly) {
  torch::manual_seed(4);
  ModelBundle bundle = TinyBundle();
  torch::NoGradGuard no_grad;
  const StaeConfig& c = bundle.config;
  torch::Tensor x = torch::randn({2, 7, c.k + 2, 3});
  torch::Tensor z_d = torch::randn({2, c.latent}), z_s = torch::randn({2, c.shape_dim});
  torch::Tensor mask = torch::ones({2, 7}, torch::kBool);
  auto guided = [&](GuidanceScales g) {
    return torch::stack(*GuidedPredictions(bundle, {{x[0], 37, z_d[0], z_s[0], g}, {x[1], 37, z_d[1], z_s[1], g}}));
  };
  auto direct = [&](bool keep_d, bool keep_s) {
    StaeInput in;
    in.x_t = x;
    in.t = torch::full({2}, 37, torch::kInt64);
    in.frame_mask = mask;
    in.dynamic = z_d;
    in.keep_dynamic = torch::full({2}, keep_d, torch::kBool);
    in.shape = z_s;
    in.keep_shape = torch::full({2}, keep_s, torch::kBool);
    return bundle.stae->forward(in);
  };
  EXPECT_TRUE(torch::allclose(guided({0, 0}), direct(false, false), 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(guided({1, 0}), direct(true, false), 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(guided({0, 1}), direct(false, true), 1e-5, 1e-6));
  torch::Tensor u = direct(false, false), d = direct(true, false), s = direct(false, true);
  EXPECT_TRUE(torch::allclose(guided({0.85f, 0.7f}),
                              u + 0.85 * (d - u) + 0.7 * (s - u), 1e-4, 1e-5));
}

TEST(GuidedPredictions, EachItemOfAMixedBatchEqualsItsPredictionAlone) {
  // What the server's scheduler does: requests at different timesteps, lengths, conditions
  // and guidance in one forward.
  torch::manual_seed(9);
  ModelBundle bundle = TinyBundle();
  torch::NoGradGuard no_grad;
  const StaeConfig& c = bundle.config;
  std::vector<DenoiseItem> items;
  const int frames[] = {5, 12, 9, 16};
  const GuidanceScales guidance[] = {{0.85f, 0.7f}, {1, 0}, {0, 0}, {2.0f, 0.3f}};
  for (int i = 0; i < 4; ++i) {
    items.push_back({torch::randn({frames[i], c.k + 2, 3}), 10 + 200 * i, torch::randn({c.latent}),
                     torch::randn({c.shape_dim}), guidance[i]});
  }
  std::vector<torch::Tensor> batched = *GuidedPredictions(bundle, items);
  ASSERT_EQ(batched.size(), items.size());
  for (size_t i = 0; i < items.size(); ++i) {
    const DenoiseItem& it = items[i];
    torch::Tensor alone = (*GuidedPredictions(bundle, {it}))[0];
    EXPECT_EQ(batched[i].sizes(), alone.sizes());
    EXPECT_LT((batched[i] - alone).abs().max().item<float>(), 1e-4f) << "item " << i;
  }
}

// A batch is its motions made one at a time: each has its own seed's noise, DDPM's
// fresh noise on every step included, and the other motions in the batch do not change it.
TEST(MotionGenerator, BatchMatchesOneAtATime) {
  torch::manual_seed(5);
  ModelBundle bundle = TinyBundle();
  MotionGenerator gen(&bundle);
  torch::Tensor z_s = *gen.ShapeEmbedding(bundle.body.TemplateMesh().vertices);
  torch::Tensor z_d = *gen.TextEmbeddings({"a person walks forward", "a person jumps", "a person waves"});
  GenerateOptions o;
  o.frames = 10;
  for (SamplerKind kind : {SamplerKind::kDdim, SamplerKind::kDdpm}) {
    o.sampler = {kind, 4};
    const std::vector<uint64_t> seeds = {3, 4, 3};
    std::vector<torch::Tensor> batch = *gen.GenerateBatch(z_d, z_s.expand({3, -1}), o, seeds);
    ASSERT_EQ(batch.size(), 3u);
    for (int b = 0; b < 3; ++b) {
      o.seed = seeds[b];
      torch::Tensor alone = *gen.Generate(z_d[b], z_s, o);
      EXPECT_LT((batch[b] - alone).abs().max().item<float>(), 1e-4f) << SamplerKindName(kind) << " motion " << b;
    }
    // Different texts, same seed: different motions.
    EXPECT_GT((batch[0] - batch[2]).abs().max().item<float>(), 1e-3f);
  }
  EXPECT_EQ(gen.GenerateBatch(z_d, z_s.expand({3, -1}), o, {1, 2}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(gen.GenerateBatch(z_d, z_s.expand({3, -1}), o, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(MotionGenerator, SameSeedSameMotionAndWorldSpaceOutput) {
  torch::manual_seed(5);
  ModelBundle bundle = TinyBundle();
  MotionGenerator gen(&bundle);
  const Mesh mesh = bundle.body.TemplateMesh();
  torch::Tensor z_s = *gen.ShapeEmbedding(mesh.vertices);
  torch::Tensor z_d = *gen.TextEmbedding("a person walks forward");
  GenerateOptions o;
  o.frames = 12;
  o.seed = 7;
  o.sampler = {SamplerKind::kDdim, 5};
  torch::Tensor a = *gen.Generate(z_d, z_s, o);
  torch::Tensor b = *gen.Generate(z_d, z_s, o);
  EXPECT_TRUE(torch::equal(a, b));
  o.seed = 8;
  EXPECT_FALSE(torch::equal(a, *gen.Generate(z_d, z_s, o)));
  EXPECT_EQ(a.sizes(), torch::IntArrayRef({12, bundle.config.k + 2, 3}));
  MeshMotion m = ToMeshMotion(bundle, a);
  EXPECT_EQ(m.num_frames(), 12);
  EXPECT_EQ(m.num_vertices(), bundle.body.num_vertices());
  EXPECT_EQ(m.num_joints(), static_cast<int>(bundle.body.parents.size()));

  o.frames = bundle.config.max_frames + 1;
  EXPECT_EQ(gen.Generate(z_d, z_s, o).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(gen.TextEmbedding("  ").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(gen.ActionEmbedding("fly").status().code(), absl::StatusCode::kInvalidArgument);
  Vertices bad = mesh.vertices;
  bad(3, 1) = std::nanf("");
  EXPECT_EQ(gen.ShapeEmbedding(bad).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(gen.ShapeEmbedding(bad.topRows(10)).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(WorldVertices, AppliesRootRotationAndTranslation) {
  ModelBundle bundle = TinyBundle();
  const int k = bundle.config.k;
  torch::Tensor x0 = torch::zeros({1, k + 2, 3});
  x0[0][0] = torch::tensor({0.3f, 0.1f, -0.2f});
  torch::Tensor still = WorldVertices(bundle, x0);
  x0[0][k] = torch::tensor({0.0f, static_cast<float>(M_PI / 2), 0.0f});  // 90 degrees about +Y
  x0[0][k + 1] = torch::tensor({1.0f, 0.9f, 2.0f});
  torch::Tensor moved = WorldVertices(bundle, x0);
  // (x, y, z) -> (z, y, -x), then translated.
  torch::Tensor expected = torch::stack({still.select(2, 2) + 1, still.select(2, 1) + 0.9,
                                         -still.select(2, 0) + 2}, 2);
  EXPECT_TRUE(torch::allclose(moved, expected, 1e-4, 1e-5));
}

TEST(MotionRows, InvertsToMeshMotionAndProjectionKeepsMeshesInTheBasis) {
  torch::manual_seed(9);
  ModelBundle bundle = TinyBundle();
  const int k = bundle.config.k;
  torch::Tensor x0 = 0.1 * torch::randn({4, k + 2, 3});
  x0.select(1, k + 1) += torch::tensor({0.5f, 0.9f, -1.0f});
  MeshMotion m = ToMeshMotion(bundle, x0);
  EXPECT_LT((MotionRows(bundle, m) - x0).abs().max().item<float>(), 1e-4f);

  // A mesh off the basis (one vertex pulled away) comes back to it: projecting again
  // changes nothing, and the joints are regressed from the projected mesh.
  m.vertices(2, 3 * 5 + 1) += 0.2f;
  ProjectOntoBasis(bundle, &m);
  const MeshMotion once = m;
  ProjectOntoBasis(bundle, &m);
  EXPECT_LT((m.vertices - once.vertices).cwiseAbs().maxCoeff(), 1e-4f);
  EXPECT_GT(std::abs(once.vertices(2, 3 * 5 + 1) - ToMeshMotion(bundle, x0).vertices(2, 3 * 5 + 1)), 1e-4f);
  torch::Tensor v = torch::from_blob(m.vertices.data(), {4, m.num_vertices(), 3}).clone();
  torch::Tensor j = torch::from_blob(m.joints.data(), {4, m.num_joints(), 3}).clone();
  EXPECT_LT((RegressJoints(bundle, v) - j).abs().max().item<float>(), 1e-5f);
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / name).string();
}

// Writes `bundle` to a temporary file called `name` and loads it back.
absl::StatusOr<ModelBundle> SavedAndLoaded(ModelBundle& bundle, const std::string& name) {
  const std::string path = TempPath(name);
  SMD_RETURN_IF_ERROR(SaveModelBundle(bundle, path));
  return LoadModelBundle(path, torch::kCPU);
}

TEST(ModelBundle, SavesAndLoadsExactly) {
  torch::manual_seed(6);
  ModelBundle bundle = TinyBundle();
  absl::StatusOr<ModelBundle> loaded = SavedAndLoaded(bundle, "tiny.smdmodel");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->action_names, bundle.action_names);
  EXPECT_EQ(loaded->vocabulary.words(), bundle.vocabulary.words());
  EXPECT_EQ(loaded->body.topology_hash, bundle.body.topology_hash);
  torch::NoGradGuard no_grad;
  StaeInput in = RandomInput(bundle.config, 1, 5);
  EXPECT_TRUE(torch::equal(bundle.stae->forward(in), loaded->stae->forward(in)));
  torch::Tensor c = torch::randn({2, bundle.config.k, 3});
  EXPECT_TRUE(torch::equal(bundle.shape.Embed(c), loaded->shape.Embed(c)));
}

// The root rows' own path (StaeConfig::root_path): its weights travel with the bundle and
// the loaded model predicts exactly as the saved one; a bundle without it (every bundle
// written before it, the 15 Dec 2026 default among them) loads without it.
TEST(ModelBundle, SavesAndLoadsTheRootPath) {
  torch::manual_seed(9);
  ModelBundle bundle = TinyBundle(/*root_path=*/true);
  {
    torch::NoGradGuard no_grad;  // a head that is no longer zero, as after training
    for (auto& p : bundle.stae->named_parameters()) {
      if (p.key().rfind("root_out.", 0) == 0) p.value().normal_();
    }
  }
  absl::StatusOr<ModelBundle> loaded = SavedAndLoaded(bundle, "rooted.smdmodel");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_TRUE(loaded->config.root_path);
  torch::NoGradGuard no_grad;
  StaeInput in = RandomInput(bundle.config, 2, 5);
  EXPECT_TRUE(torch::equal(bundle.stae->forward(in), loaded->stae->forward(in)));

  ModelBundle plain = TinyBundle();
  absl::StatusOr<ModelBundle> plain_loaded = SavedAndLoaded(plain, "plain.smdmodel");
  ASSERT_TRUE(plain_loaded.ok()) << plain_loaded.status();
  EXPECT_FALSE(plain_loaded->config.root_path);
}

TEST(ModelBundle, CarriesTheShapeSpaceOfItsBodyModel) {
  const BodyModel& body = testing::SharedProceduralBody(2000);
  ModelBundle bundle = TinyBundle();
  absl::StatusOr<ModelBundle> loaded = SavedAndLoaded(bundle, "shaped.smdmodel");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  ASSERT_EQ(loaded->body.num_shape_components(), body.num_shape_components());
  EXPECT_EQ(loaded->body.shape_components[0].name, body.shape_components[0].name);

  // Zero parameters: the template; others: the body model's own shaping.
  absl::StatusOr<Vertices> zero = loaded->body.ShapedVertices({}, "shape");
  ASSERT_TRUE(zero.ok()) << zero.status();
  EXPECT_TRUE(zero->isApprox(body.v_template, 1e-6f));
  std::vector<float> betas(body.num_shape_components(), 0.0f);
  betas[0] = 1.5f;
  betas.back() = -0.75f;
  absl::StatusOr<Vertices> shaped = loaded->body.ShapedVertices(betas, "shape");
  ASSERT_TRUE(shaped.ok()) << shaped.status();
  Eigen::VectorXf b = Eigen::Map<Eigen::VectorXf>(betas.data(), betas.size());
  Eigen::VectorXf offsets = body.shapedirs * b;  // [N * 3], row 3 v + axis
  Vertices expected = body.v_template;
  for (int v = 0; v < body.num_vertices(); ++v) {
    for (int a = 0; a < 3; ++a) expected(v, a) += offsets(3 * v + a);
  }
  EXPECT_LT((*shaped - expected).cwiseAbs().maxCoeff(), 1e-5f);
  EXPECT_GT((*shaped - *zero).cwiseAbs().maxCoeff(), 1e-3f);

  std::vector<float> too_many(body.num_shape_components() + 1, 0.0f);
  absl::Status many = loaded->body.ShapedVertices(too_many, "body.shape.values").status();
  EXPECT_EQ(many.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(many.message().find("body.shape.values: has"), std::string::npos) << many;
  absl::Status far = loaded->body.ShapedVertices({100.0f}, "body.shape.values").status();
  EXPECT_NE(far.message().find("body.shape.values[0]: 100 is outside the range of " + body.shape_components[0].name),
            std::string::npos)
      << far;
  EXPECT_FALSE(loaded->body.ShapedVertices({std::nanf("")}, "v").ok());
}

TEST(ModelBundle, CarriesTheSkinningWeightsThatFootLockingBends) {
  const BodyModel& body = testing::SharedProceduralBody(2000);
  ModelBundle bundle = TinyBundle();
  absl::StatusOr<ModelBundle> loaded = SavedAndLoaded(bundle, "skinned.smdmodel");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  absl::StatusOr<LegRig> legs = loaded->body.Legs();
  ASSERT_TRUE(legs.ok()) << legs.status();
  EXPECT_TRUE(legs->weights.isApprox(body.weights));
  ASSERT_EQ(legs->legs.size(), 2u);
  EXPECT_EQ(body.joint_names[legs->legs[0].knee], "left_knee");
  EXPECT_EQ(body.joint_names[legs->legs[1].hip], "right_hip");
  EXPECT_EQ(legs->legs[0].sole, loaded->body.left_foot);

  // Weights for another mesh, or not summing to 1, are refused at load.
  const std::string path = TempPath("skinned.smdmodel");
  ModelBundle short_weights = TinyBundle();
  short_weights.body.skinning_weights = short_weights.body.skinning_weights.slice(0, 1);
  ASSERT_TRUE(SaveModelBundle(short_weights, path).ok());
  absl::Status s = LoadModelBundle(path, torch::kCPU).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(s.message().find("skinning weights are not"), std::string::npos) << s;
  ModelBundle doubled = TinyBundle();
  doubled.body.skinning_weights = 2 * doubled.body.skinning_weights;
  ASSERT_TRUE(SaveModelBundle(doubled, path).ok());
  EXPECT_EQ(LoadModelBundle(path, torch::kCPU).status().code(), absl::StatusCode::kDataLoss);
  // A bundle from before the weights were stored loads, but has no legs to bend.
  ModelBundle old = TinyBundle();
  old.body.skinning_weights = torch::Tensor();
  ASSERT_TRUE(SaveModelBundle(old, path).ok());
  loaded = LoadModelBundle(path, torch::kCPU);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->body.Legs().status().code(), absl::StatusCode::kFailedPrecondition);
}

TEST(ModelBundle, CarriesItsGenerationDefaults) {
  torch::manual_seed(6);
  ModelBundle bundle = TinyBundle();
  // What a bundle that never stored them loads with: DDIM-50, Table 1's scales.
  EXPECT_EQ(bundle.defaults.sampler.kind, SamplerKind::kDdim);
  EXPECT_EQ(bundle.defaults.sampler.steps, 50);
  bundle.defaults.sampler = {SamplerKind::kDdpm, 40};
  bundle.defaults.guidance = {1.25f, 0.5f};
  absl::StatusOr<ModelBundle> loaded = SavedAndLoaded(bundle, "defaults.smdmodel");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->defaults.sampler.kind, SamplerKind::kDdpm);
  EXPECT_EQ(loaded->defaults.sampler.steps, 40);
  EXPECT_EQ(loaded->defaults.guidance.dynamic, 1.25f);
  EXPECT_EQ(loaded->defaults.guidance.shape, 0.5f);
  const GenerateOptions options = DefaultGenerateOptions(*loaded);
  EXPECT_EQ(options.sampler.steps, 40);
  EXPECT_EQ(options.guidance.dynamic, 1.25f);

  // Defaults that cannot run are refused at load, naming the field.
  bundle.defaults.sampler.steps = bundle.diffusion_steps + 1;
  absl::StatusOr<ModelBundle> bad = SavedAndLoaded(bundle, "bad-defaults.smdmodel");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("generation_defaults.steps"), std::string::npos) << bad.status();
  bundle.defaults.sampler.steps = 10;
  bundle.defaults.guidance.shape = 11;
  bad = SavedAndLoaded(bundle, "bad-guidance.smdmodel");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("guidance_shape"), std::string::npos) << bad.status();
}

// The bundle carries the noise schedule it was trained with, and generation samples on it.
TEST(ModelBundle, CarriesItsNoiseSchedule) {
  torch::manual_seed(6);
  ModelBundle bundle = TinyBundle();
  EXPECT_EQ(bundle.noise_shift, 1.0);
  bundle.noise_shift = 2.5;
  absl::StatusOr<ModelBundle> loaded = SavedAndLoaded(bundle, "shifted.smdmodel");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->noise_shift, 2.5);
  MotionGenerator generator(&*loaded);
  const NoiseSchedule expected = *NoiseSchedule::Cosine(loaded->diffusion_steps, 2.5);
  const NoiseSchedule plain = *NoiseSchedule::Cosine(loaded->diffusion_steps);
  const int t = loaded->diffusion_steps / 2;
  EXPECT_EQ(generator.schedule().alpha_bar(t), expected.alpha_bar(t));
  EXPECT_LT(generator.schedule().alpha_bar(t), plain.alpha_bar(t));

  for (double shift : {-1.0, 1e-300, 1e300}) {
    bundle.noise_shift = shift;
    absl::StatusOr<ModelBundle> bad = SavedAndLoaded(bundle, "bad-shift.smdmodel");
    ASSERT_FALSE(bad.ok()) << shift;
    EXPECT_NE(bad.status().message().find("noise_shift"), std::string::npos) << bad.status();
  }
}

// The bundle stores its prompt mapper's WordNet index and loads it back instead of
// indexing its vocabulary again; an index that maps onto a word the model lacks is refused.
TEST(ModelBundle, StoresItsPromptIndex) {
  SMD_WORDNET_OR_SKIP(wordnet);
  torch::manual_seed(6);
  ModelBundle bundle = TinyBundle();
  bundle.prompt_mapper = std::make_shared<const PromptMapper>(bundle.vocabulary, wordnet);
  ASSERT_FALSE(bundle.prompt_mapper->lemma_index().empty());
  absl::StatusOr<ModelBundle> loaded = SavedAndLoaded(bundle, "indexed.smdmodel");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  ASSERT_NE(loaded->prompt_mapper, nullptr);
  EXPECT_EQ(loaded->prompt_mapper->lemma_index(), bundle.prompt_mapper->lemma_index());
  EXPECT_EQ(loaded->prompt_mapper->Map("a person strolls").text, "a person walks");

  PromptMapper::LemmaIndex bad = bundle.prompt_mapper->lemma_index();
  bad["walk/verb"] = "flies";
  bundle.prompt_mapper = std::make_shared<const PromptMapper>(bundle.vocabulary, wordnet, bad);
  absl::StatusOr<ModelBundle> refused = SavedAndLoaded(bundle, "bad-index.smdmodel");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("prompt_index"), std::string::npos) << refused.status();
  EXPECT_NE(refused.status().message().find("flies"), std::string::npos) << refused.status();
}

TEST(MotionGenerator, BatchedEmbeddingsEqualSingleOnes) {
  torch::manual_seed(7);
  ModelBundle bundle = TinyBundle();
  MotionGenerator generator(&bundle);
  const Vertices a = bundle.body.TemplateMesh().vertices;
  const Vertices b = a * 1.1f;
  absl::StatusOr<torch::Tensor> shapes = generator.ShapeEmbeddings({a, b, a});
  ASSERT_TRUE(shapes.ok()) << shapes.status();
  ASSERT_EQ(shapes->size(0), 3);
  EXPECT_TRUE(torch::allclose((*shapes)[0], *generator.ShapeEmbedding(a), 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose((*shapes)[1], *generator.ShapeEmbedding(b), 1e-5, 1e-6));
  EXPECT_FALSE(torch::allclose((*shapes)[0], (*shapes)[1]));

  // Texts of different lengths are padded to the longest; padding changes nothing.
  const std::vector<std::string> texts = {"a person runs", "a person walks forward a person runs", "walks"};
  absl::StatusOr<torch::Tensor> z = generator.TextEmbeddings(texts);
  ASSERT_TRUE(z.ok()) << z.status();
  for (size_t i = 0; i < texts.size(); ++i) {
    EXPECT_TRUE(torch::allclose((*z)[static_cast<int64_t>(i)], *generator.TextEmbedding(texts[i]), 1e-4, 1e-5))
        << texts[i];
  }
  absl::StatusOr<torch::Tensor> actions = generator.ActionEmbeddings({"jump", "walk"});
  ASSERT_TRUE(actions.ok());
  EXPECT_TRUE(torch::allclose((*actions)[1], *generator.ActionEmbedding("walk")));

  // A bad input fails the call and is named by its index.
  absl::StatusOr<torch::Tensor> bad = generator.ActionEmbeddings({"walk", "moonwalk"});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message().rfind("[1] ", 0), 0u) << bad.status();
  EXPECT_FALSE(generator.TextEmbeddings({"walks", " "}).ok());
  EXPECT_FALSE(generator.ShapeEmbeddings({a, Vertices(3, 3)}).ok());
}

TEST(GuidedPredictions, ReturnsAStatusInsteadOfThrowing) {
  ModelBundle bundle = TinyBundle();
  const StaeConfig& c = bundle.config;
  // Rows of the wrong width: LibTorch throws inside the forward.
  absl::StatusOr<std::vector<torch::Tensor>> bad =
      GuidedPredictions(bundle, {{torch::randn({5, c.k + 7, 3}), 10, torch::randn({c.latent}),
                                  torch::randn({c.shape_dim}), GuidanceScales{}}});
  EXPECT_FALSE(bad.ok());
  EXPECT_FALSE(GuidedPredictions(bundle, {}).ok());
  EXPECT_FALSE(DecodeSample(bundle, torch::randn({5, c.k + 7, 3})).ok());
}

TEST(ModelBundle, DetectsCorruptionAndRejectsAnotherTopology) {
  ModelBundle bundle = TinyBundle();
  const std::string path = TempPath("corrupt.smdmodel");
  ASSERT_TRUE(SaveModelBundle(bundle, path).ok());
  std::string bytes = *ReadFileToString(path);
  bytes[bytes.size() / 2] ^= 0x20;
  ASSERT_TRUE(WriteFileAtomically(path, bytes).ok());
  EXPECT_EQ(LoadModelBundle(path, torch::kCPU).status().code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(LoadModelBundle(TempPath("missing.smdmodel"), torch::kCPU).status().code(),
            absl::StatusCode::kNotFound);

  EXPECT_TRUE(CheckBundleTopology(bundle, bundle.body.TemplateMesh()).ok());
  Mesh sphere = MakeIcosphere(3);
  absl::Status other = CheckBundleTopology(bundle, sphere);
  EXPECT_EQ(other.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(other.message().find("topology"), std::string::npos) << other;
  // Same vertex count, different faces: still refused.
  Mesh rewired = bundle.body.TemplateMesh();
  rewired.faces(0, 2) = rewired.faces(rewired.faces.rows() / 2, 0);
  EXPECT_EQ(CheckBundleTopology(bundle, rewired).code(), absl::StatusCode::kFailedPrecondition);

  // A bundle whose shape model was trained for another body is refused at load.
  ModelBundle mixed = TinyBundle();
  mixed.shape.topology_hash ^= 1;
  ASSERT_TRUE(SaveModelBundle(mixed, path).ok());
  EXPECT_EQ(LoadModelBundle(path, torch::kCPU).status().code(), absl::StatusCode::kDataLoss);
}

// The bundle's arrays as saved, for tests that change one and write them back.
NpzArrays SavedArrays(ModelBundle& bundle, const std::string& path) {
  EXPECT_TRUE(SaveModelBundle(bundle, path).ok());
  absl::StatusOr<NpzArrays> arrays = ReadArrayFile(path, kModelBundleMagic, kModelBundleVersion);
  EXPECT_TRUE(arrays.ok()) << arrays.status();
  return *arrays;
}

TEST(ModelBundle, RefusesWeightsThatDoNotFitItsConfigNamingTheEntry) {
  ModelBundle bundle = TinyBundle();
  const std::string path = TempPath("refit.smdmodel");
  const NpzArrays saved = SavedArrays(bundle, path);
  std::string some_weight;
  for (const auto& [name, array] : saved) {
    if (name.rfind("stae/", 0) == 0 && array.ndim() == 2) some_weight = name;
  }
  ASSERT_FALSE(some_weight.empty());
  // Each change, written back, must be refused with DATA_LOSS naming what is wrong.
  auto refused = [&](const std::function<void(NpzArrays&)>& change, const std::string& expected) {
    NpzArrays arrays = saved;
    change(arrays);
    ASSERT_TRUE(WriteArrayFile(path, kModelBundleMagic, kModelBundleVersion, arrays).ok());
    absl::Status s = LoadModelBundle(path, torch::kCPU).status();
    EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss) << s;
    EXPECT_NE(s.message().find(expected), std::string::npos) << s;
  };
  refused([&](NpzArrays& a) { a.erase(some_weight); }, "\"" + some_weight + "\" are missing");
  refused([&](NpzArrays& a) { a[some_weight].shape[1] -= 1; a[some_weight].data.resize(
                                  a[some_weight].num_elements() * 4); },
          "\"" + some_weight + "\" are [");
  refused([&](NpzArrays& a) { a["stae/bogus.weight"] = MakeNpyArray<float>({1}, std::vector<float>{0}); },
          "\"stae/bogus.weight\" belong to no part");
  refused([&](NpzArrays& a) { a["shape/net/bogus"] = MakeNpyArray<float>({1}, std::vector<float>{0}); }, "shape/net/bogus");
  // Arrays of the wrong dtype are refused, not read as floats.
  refused([&](NpzArrays& a) {
    a["template_vertices"] = TensorToArray(bundle.body.template_vertices.to(torch::kFloat64));
  }, "\"template_vertices\" is not float32");
  refused([&](NpzArrays& a) {
    a["faces"] = TensorToArray(bundle.body.faces.to(torch::kInt32));
  }, "faces are not [M, 3] int64");
  refused([&](NpzArrays& a) {
    torch::Tensor f = bundle.body.faces.clone();
    f[0][0] = bundle.body.num_vertices();
    a["faces"] = TensorToArray(f);
  }, "outside [0, ");
  refused([&](NpzArrays& a) { a["meta"] = MakeNpyArray<float>({1}, std::vector<float>{0}); }, "\"meta\" is not a string");
}

// The fuzz input that crashed LibTorch 1.13's archive reader
// (fuzz/corpus/model_bundle/regress-libtorch-archive: a mode byte, then a LibTorch archive
// whose TorchScript type declaration under archive/code/ is mutated) as the file it came
// from, a version-2 bundle: refused by its version, with what to do, before anything parses
// its payload.
TEST(ModelBundle, RefusesTheLibTorchArchivesOfEarlierVersionsSayingWhatToDo) {
  const std::string input = testing::FuzzCorpusFile("model_bundle", "regress-libtorch-archive");
  ASSERT_GT(input.size(), 1000u);
  ASSERT_EQ(input.substr(1, 2), "PK");  // a zip: the LibTorch archive
  ByteWriter w;
  w.PutRaw(kModelBundleMagic, 8);
  w.PutU32(2);
  w.PutU64(input.size() - 1);
  w.PutRaw(input.data() + 1, input.size() - 1);
  w.PutU32(Crc32(w.bytes().data(), w.size()));
  const std::string path = TempPath("libtorch-archive.smdmodel");
  ASSERT_TRUE(WriteFileAtomically(path, w.bytes()).ok());
  absl::Status s = LoadModelBundle(path, torch::kCPU).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kFailedPrecondition) << s;
  EXPECT_NE(s.message().find("format version 2, this build reads version 3"), std::string::npos) << s;
  EXPECT_NE(s.message().find("smd train resumes from its last checkpoint"), std::string::npos) << s;
}

}  // namespace
}  // namespace smd
