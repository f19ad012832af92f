#include <algorithm>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "core/data/dataset_builder.h"
#include "core/data/motion_source.h"
#include "core/model/model_bundle.h"
#include "core/model/motion_generator.h"
#include "core/model/root_trajectory.h"
#include "core/spectral/tensor_transform.h"
#include "core/train/losses.h"
#include "core/train/motion_training_set.h"
#include "core/train/shape_trainer.h"
#include "core/train/train_config.h"
#include "core/train/trainer.h"
#include "core/util/file_util.h"
#include "tests/data/sine_motion.h"
#include "tests/model/scripted_text_module.h"
#include "tests/testing/procedural_bodies.h"
#include "tests/testing/wordnet.h"

namespace smd {
namespace {

// Per process: CTest runs these tests as parallel processes, each building its own fixture.
std::string TempDir(const std::string& name) {
  const std::string dir = (std::filesystem::path(::testing::TempDir()) /
                           ("smd_train_" + std::to_string(::getpid()) + "_" + name)).string();
  std::filesystem::remove_all(dir);
  return dir;
}

constexpr int kK = 16;

// A small dataset (sine clips on the 2,000-vertex procedural body, k = 16) and a shape
// model trained on it, built once per test binary.
struct Fixture {
  const BodyModel* body = nullptr;
  SpectralBasis basis;
  std::string dataset, shape_model;
  std::string four_clips;  // 4 one-window clips of 4 subjects, all in the train split
};

const Fixture& Shared() {
  static const Fixture* f = [] {
    auto* out = new Fixture;
    out->body = &testing::SharedProceduralBody(2000);
    out->basis = *ComputeSpectralBasis(out->body->TemplateMesh(), {.k = kK});
    out->dataset = TempDir("dataset");
    const BodyModel& body = *out->body;
    CallbackMotionSource source(
        "sine", 8,
        [&body](int64_t i) -> absl::StatusOr<MotionClip> {
          return testing::MakeSineClip(body, static_cast<int>(i / 2), static_cast<int>(i % 2), 40, 20);
        },
        {"wave", "sway"});
    DatasetBuildOptions o;
    o.out_dir = out->dataset;
    o.k = kK;
    o.window = 20;
    o.stride = 10;
    o.mirror = true;
    o.progress = false;
    o.split_ratios = {0.5, 0.25, 0.25};
    absl::StatusOr<DatasetBuildReport> r = BuildDataset(body, out->basis, source, o);
    EXPECT_TRUE(r.ok()) << r.status();
    ShapeTrainConfig sc;
    sc.dataset = out->dataset;
    sc.out = TempDir("shape");
    sc.model.k = kK;
    sc.model.latent = 16;
    sc.model.codec = {8, 8, 8, 4, 3};
    sc.bodies_per_batch = 4;
    sc.steps = 40;
    sc.log_every = 10;
    absl::StatusOr<ShapeTrainReport> shape = TrainShapeModel(sc, torch::kCPU, false);
    EXPECT_TRUE(shape.ok()) << shape.status();
    out->shape_model = shape.ok() ? shape->model : "";

    out->four_clips = TempDir("four_clips");
    CallbackMotionSource four(
        "sine4", 4,
        [&body](int64_t i) -> absl::StatusOr<MotionClip> {
          return testing::MakeSineClip(body, static_cast<int>(i), 0, 20, 20);
        },
        {"wave"});
    o.out_dir = out->four_clips;
    o.mirror = false;
    o.split_ratios = {1, 0, 0};
    absl::StatusOr<DatasetBuildReport> r4 = BuildDataset(body, out->basis, four, o);
    EXPECT_TRUE(r4.ok()) << r4.status();
    return out;
  }();
  return *f;
}

TrainConfig TinyTrainConfig(const std::string& out) {
  const Fixture& fx = Shared();
  TrainConfig c;
  c.dataset = fx.dataset;
  c.shape_model = fx.shape_model;
  c.out = out;
  c.model.k = kK;
  c.model.latent = 32;
  c.model.heads = 4;
  c.model.layers = 2;
  c.model.feedforward = 64;
  c.model.dropout = 0;
  c.model.max_frames = 20;
  c.model.codec = {8, 8, 8, 4, 3};
  c.model.text_width = 16;
  c.model.text_layers = 1;
  c.model.text_heads = 2;
  c.diffusion_steps = 100;
  c.batch = 4;
  c.min_frames = 20;
  c.max_frames = 20;
  c.warmup_steps = 10;
  c.lr = 2e-3f;
  c.checkpoint_every = 10;
  c.validate_every = 50;
  c.validation_batches = 2;
  c.log_every = 5;
  return c;
}

// The canonical-mesh loss computed through Parseval equals decoding both coefficient sets
// with the basis and comparing the meshes vertex by vertex.
TEST(Losses, CanonicalMeshLossEqualsExplicitDecoding) {
  const Fixture& fx = Shared();
  torch::Tensor U = *BasisTensor(fx.basis, torch::kCPU);  // [N, k]
  torch::manual_seed(0);
  torch::Tensor pred = 0.1 * torch::randn({2, 5, kK, 3}), target = 0.1 * torch::randn({2, 5, kK, 3});
  torch::Tensor mask = torch::ones({2, 5}, torch::kBool);
  mask[1][4] = false;
  const int N = fx.body->num_vertices();
  torch::Tensor mesh_pred = U.matmul(pred), mesh_target = U.matmul(target);  // [2, 5, N, 3]
  torch::Tensor per_frame = (mesh_pred - mesh_target).square().sum({2, 3}) / (3.0 * N);
  torch::Tensor explicit_loss = (per_frame * mask).sum() / mask.sum();
  torch::Tensor parseval = CanonicalMeshLoss(pred, target, mask, N);
  EXPECT_NEAR(parseval.item<double>(), explicit_loss.item<double>(),
              1e-5 * explicit_loss.item<double>());
}

TEST(Losses, ZeroForAPerfectPredictionAndBlindToPadding) {
  const int k = 4;
  Normalizer n = *Normalizer::FromTensors(torch::zeros({k + 2, 3}), 2 * torch::ones({k + 2, 3}));
  torch::manual_seed(1);
  torch::Tensor target = torch::randn({2, 6, k + 2, 3});
  torch::Tensor mask = torch::ones({2, 6}, torch::kBool);
  mask[0].slice(0, 4).fill_(false);
  LossWeights w;
  w.foot = 1;
  w.ground = 1;
  const torch::Tensor feet = torch::randn({3, k});
  LossTerms same = ComputeLosses(target, target, mask, n, CoefficientWeights(n), 100, w, feet);
  EXPECT_EQ(same.total.item<float>(), 0.0f);
  torch::Tensor pred = target + 0.1 * torch::randn_like(target);
  LossTerms a = ComputeLosses(pred, target, mask, n, CoefficientWeights(n), 100, w, feet);
  torch::Tensor changed = pred.clone();
  changed[0].slice(0, 4).add_(50.0);  // only padded frames
  LossTerms b = ComputeLosses(changed, target, mask, n, CoefficientWeights(n), 100, w, feet);
  EXPECT_GT(a.total.item<float>(), 0);
  EXPECT_FLOAT_EQ(a.total.item<float>(), b.total.item<float>());
  for (const torch::Tensor& term :
       {a.diffusion, a.coefficient, a.mesh, a.position, a.residual, a.foot, a.ground}) {
    EXPECT_GT(term.item<float>(), 0);
  }
}

// L_foot compares how the soles move, not where they are: a body whose canonical mesh is
// off by the same amount in every frame has feet that move as the data's, while a sole that
// slides under a correct root does not.
TEST(Losses, FootLossSeesSlidingSolesNotAConstantOffset) {
  const int k = 4;
  Normalizer n = *Normalizer::FromTensors(torch::zeros({k + 2, 3}), torch::ones({k + 2, 3}));
  torch::manual_seed(2);
  torch::Tensor target = torch::zeros({1, 6, k + 2, 3});  // a still body at the origin
  target.slice(2, 0, k).copy_(torch::randn({k, 3}).expand({1, 6, k, 3}));
  torch::Tensor mask = torch::ones({1, 6}, torch::kBool);
  LossWeights w;
  w.foot = 1;
  const torch::Tensor feet = torch::eye(k).slice(0, 0, 2);  // "soles" = the first two rows
  torch::Tensor offset = target.clone();
  offset.slice(2, 0, k).add_(0.3);
  LossTerms o = ComputeLosses(offset, target, mask, n, CoefficientWeights(n), 100, w, feet);
  EXPECT_GT(o.mesh.item<float>(), 0);
  EXPECT_NEAR(o.foot.item<float>(), 0, 1e-10);
  torch::Tensor sliding = target.clone();
  sliding.select(2, 0).add_(0.05 * torch::arange(6, torch::kFloat32).unsqueeze(1));  // row 0 moves
  LossTerms s = ComputeLosses(sliding, target, mask, n, CoefficientWeights(n), 100, w, feet);
  EXPECT_EQ(s.position.item<float>(), 0);
  EXPECT_EQ(s.residual.item<float>(), 0);
  EXPECT_NEAR(s.foot.item<float>(), 0.05f * 0.05f / 2, 1e-6);  // one of two soles, each axis
}

// A body that sinks keeps its soles moving as the data's (L_foot 0) but its lowest sole
// below the data's: L_ground is the squared depth.
TEST(Losses, GroundLossSeesSinkingFeet) {
  const int k = 4;
  Normalizer n = *Normalizer::FromTensors(torch::zeros({k + 2, 3}), torch::ones({k + 2, 3}));
  torch::manual_seed(3);
  torch::Tensor target = torch::zeros({1, 6, k + 2, 3});
  target.slice(2, 0, k).copy_(torch::randn({k, 3}).expand({1, 6, k, 3}));
  target.select(2, k + 1).select(2, 1).fill_(0.9);  // pelvis height
  torch::Tensor mask = torch::ones({1, 6}, torch::kBool);
  LossWeights w;
  w.ground = 1;
  const torch::Tensor feet = torch::eye(k).slice(0, 0, 2);
  torch::Tensor sunk = target.clone();
  sunk.select(2, k + 1).select(2, 1).sub_(0.02);
  LossTerms l = ComputeLosses(sunk, target, mask, n, CoefficientWeights(n), 100, w, feet);
  EXPECT_NEAR(l.foot.item<float>(), 0, 1e-10);
  EXPECT_NEAR(l.ground.item<float>(), 0.02f * 0.02f, 1e-7);
}

// The world-position losses integrate the predicted velocities along the data's headings.
// Along the prediction's own, a heading the model gets wrong by +-0.6 rad makes 0.8 of the
// data's speed cheaper in L_res than the speed itself (the best guess is cos 0.6 = 0.83 of
// it), which is how the bundle of 15 Dec 2026 learnt to walk at half the data's pace.
TEST(Losses, AHeadingErrorDoesNotMakeASlowerPathCheaper) {
  const int k = 4, frames = 8;
  Normalizer n = *Normalizer::FromTensors(torch::zeros({k + 2, 3}), torch::ones({k + 2, 3}));
  torch::Tensor target = torch::zeros({1, frames, k + 2, 3});
  target.select(2, k).select(2, 1).copy_(0.1 * torch::arange(frames, torch::kFloat32));  // turning
  target.select(2, k + 1).select(2, 1).fill_(0.9);
  target.select(2, k + 1).select(2, 2).fill_(0.07);  // forward, in the heading frame
  torch::Tensor mask = torch::ones({1, frames}, torch::kBool);
  LossWeights w;
  auto residual = [&](double speed, double heading_error) {
    torch::Tensor pred = target.clone();
    pred.select(2, k).select(2, 1).add_(heading_error);
    pred.select(2, k + 1).select(2, 2).mul_(speed);
    return ComputeLosses(pred, target, mask, n, CoefficientWeights(n), 100, w).residual.item<double>();
  };
  EXPECT_EQ(residual(1.0, 0.6), 0.0);
  EXPECT_LT(residual(1.0, 0.6) + residual(1.0, -0.6), residual(0.8, 0.6) + residual(0.8, -0.6));
  EXPECT_GT(residual(0.8, 0.0), 0.0);
}

// Training crops start facing +Z whatever way their clip faced there (the sine clips turn
// as they go, and half are mirrored), with the root re-centred.
TEST(MotionTrainingSet, BatchesStartAtTheOriginFacingPlusZ) {
  const Fixture& fx = Shared();
  Dataset dataset = *OpenDataset(fx.dataset);
  MotionTrainingSet train = *MotionTrainingSet::Load(dataset, "train", kK);
  float raw_heading = 0;
  for (const TrainingSample& s : train.samples()) {
    raw_heading = std::max(raw_heading, HeadingAngle(s.rows.select(1, kK)).abs().max().item<float>());
  }
  ASSERT_GT(raw_heading, 0.5f) << "the clips must turn for this test to mean anything";
  std::mt19937_64 rng(3);
  MotionBatch batch = train.SampleBatch(rng, 16, 5, 20);
  torch::Tensor start = batch.x0.select(1, 0);  // [B, k + 2, 3]
  EXPECT_LT(HeadingAngle(start.select(1, kK)).abs().max().item<float>(), 1e-4f);
  EXPECT_LT(start.select(1, kK + 1).select(1, 0).abs().max().item<float>(), 1e-6f);
  EXPECT_LT(start.select(1, kK + 1).select(1, 2).abs().max().item<float>(), 1e-6f);
}

TEST(TrainConfig, PresetsAndStrictParsing) {
  TrainConfig paper = *TrainPreset("paper");
  EXPECT_EQ(paper.model.k, 1024);
  EXPECT_EQ(paper.model.latent, 256);
  EXPECT_EQ(paper.model.heads, 8);
  EXPECT_FLOAT_EQ(paper.model.dropout, 0.2f);
  EXPECT_FLOAT_EQ(paper.lr, 1e-4f);
  EXPECT_EQ(paper.batch, 32);
  EXPECT_FLOAT_EQ(paper.weights.position, 50);
  EXPECT_FLOAT_EQ(paper.weights.residual, 1e4);
  absl::StatusOr<TrainConfig> c =
      ParseTrainConfig(R"({"preset": "paper", "steps": 7, "model": {"layers": 3}})", "t.json");
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->steps, 7);
  EXPECT_EQ(c->model.layers, 3);
  EXPECT_EQ(c->model.k, 1024);
  absl::StatusOr<TrainConfig> typo = ParseTrainConfig(R"({"setps": 7})", "t.json");
  EXPECT_EQ(typo.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(typo.status().message().find("setps"), std::string::npos);
  EXPECT_FALSE(ParseTrainConfig(R"({"model": {"latent": 30, "heads": 4}})", "t.json").ok());
  EXPECT_FALSE(ParseTrainConfig(R"({"preset": "gpu"})", "t.json").ok());
  EXPECT_FALSE(ParseTrainConfig(R"({"lr": "fast"})", "t.json").ok());
  // A round trip through JSON keeps every field.
  EXPECT_EQ(TrainConfigToJson(*ParseTrainConfig(TrainConfigToJson(paper), "x")), TrainConfigToJson(paper));
}

std::vector<double> Losses(const std::string& metrics) {
  std::vector<double> out;
  std::ifstream in(metrics);
  for (std::string line; std::getline(in, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    if (j.contains("mean_loss")) out.push_back(j["mean_loss"].get<double>());
  }
  return out;
}

// A tiny model overfits the handful of training windows: the loss falls at least tenfold.
TEST(Trainer, TinyModelOverfitsAFewClips) {
  const Fixture& fx = Shared();
  TrainConfig c = TinyTrainConfig(TempDir("overfit"));
  c.dataset = fx.four_clips;
  c.steps = 400;
  // Every condition kept, so (subject, action) names one window and the x0 prediction can
  // become exact even at high noise.
  c.drop_dynamic = 0;
  c.drop_shape = 0;
  c.text_fraction = 0;
  c.checkpoint_every = 400;
  c.log_every = 20;
  absl::StatusOr<TrainReport> r = TrainDenoiser(c, *fx.body, fx.basis, torch::kCPU, false);
  ASSERT_TRUE(r.ok()) << r.status();
  std::vector<double> losses = Losses(c.out + "/" + kMetricsFileName);
  ASSERT_GE(losses.size(), 10u);
  EXPECT_LT(losses.back() * 10, losses.front()) << losses.front() << " -> " << losses.back();
  ASSERT_TRUE(std::filesystem::exists(r->bundle));

  // The bundle it wrote loads and generates.
  absl::StatusOr<ModelBundle> bundle = LoadModelBundle(r->bundle, torch::kCPU);
  ASSERT_TRUE(bundle.ok()) << bundle.status();
  MotionGenerator gen(&*bundle);
  torch::Tensor z_s = *gen.ShapeEmbedding(bundle->body.TemplateMesh().vertices);
  torch::Tensor z_d = *gen.ActionEmbedding("wave");
  GenerateOptions o;
  o.frames = 20;
  o.sampler = {SamplerKind::kDdim, 10};
  absl::StatusOr<torch::Tensor> x0 = gen.Generate(z_d, z_s, o);
  ASSERT_TRUE(x0.ok()) << x0.status();
  EXPECT_TRUE(x0->isfinite().all().item<bool>());
}

// Stopping and resuming from the checkpoint gives exactly the weights of an uninterrupted run.
TEST(Trainer, ResumeIsExact) {
  const Fixture& fx = Shared();
  TrainConfig straight = TinyTrainConfig(TempDir("straight"));
  straight.steps = 20;
  ASSERT_TRUE(TrainDenoiser(straight, *fx.body, fx.basis, torch::kCPU, false).ok());

  TrainConfig resumed = straight;
  resumed.out = TempDir("resumed");
  absl::StatusOr<TrainReport> first = TrainDenoiser(resumed, *fx.body, fx.basis, torch::kCPU, false, 10);
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_EQ(first->steps, 10);
  EXPECT_TRUE(first->bundle.empty());
  absl::StatusOr<TrainReport> second = TrainDenoiser(resumed, *fx.body, fx.basis, torch::kCPU, false);
  ASSERT_TRUE(second.ok()) << second.status();
  EXPECT_EQ(second->resumed_from, 10);

  ModelBundle a = *LoadModelBundle(straight.out + "/" + kBundleFileName, torch::kCPU);
  ModelBundle b = *LoadModelBundle(resumed.out + "/" + kBundleFileName, torch::kCPU);
  auto pa = a.stae->named_parameters(), pb = b.stae->named_parameters();
  for (const auto& p : pa) EXPECT_TRUE(torch::equal(p.value(), pb[p.key()])) << p.key();
  EXPECT_EQ(Losses(straight.out + "/" + kMetricsFileName),
            Losses(resumed.out + "/" + kMetricsFileName));

  // Resuming a finished run rewrites the bundle and reports the run's last losses.
  absl::StatusOr<TrainReport> again = TrainDenoiser(resumed, *fx.body, fx.basis, torch::kCPU, false);
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ(again->resumed_from, 20);
  EXPECT_GT(again->final_loss, 0);
  EXPECT_DOUBLE_EQ(again->final_loss, second->final_loss);
  EXPECT_DOUBLE_EQ(again->validation_loss, second->validation_loss);

  // A run directory that was moved resumes where it is (its location is not its config).
  TrainConfig moved = resumed;
  moved.out = resumed.out + "-moved";
  std::filesystem::rename(resumed.out, moved.out);
  absl::StatusOr<TrainReport> there = TrainDenoiser(moved, *fx.body, fx.basis, torch::kCPU, false);
  ASSERT_TRUE(there.ok()) << there.status();
  EXPECT_EQ(there->resumed_from, 20);
  std::filesystem::rename(moved.out, resumed.out);

  // Resuming under another config is refused instead of silently mixing runs.
  TrainConfig other = resumed;
  other.lr = 1e-5f;
  const std::string recorded = *ReadFileToString(resumed.out + "/config.json");
  EXPECT_EQ(TrainDenoiser(other, *fx.body, fx.basis, torch::kCPU, false).status().code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(*ReadFileToString(resumed.out + "/config.json"), recorded);  // the run's record is kept
}

// A run started from another run's checkpoint (TrainConfig::init) begins with its networks:
// with the learning rate and the EMA frozen, the bundle it writes holds the first run's
// weights exactly. A checkpoint of another model config is refused, naming a weight.
TEST(Trainer, InitStartsFromAnotherRunsNetworks) {
  const Fixture& fx = Shared();
  TrainConfig first = TinyTrainConfig(TempDir("init_first"));
  first.steps = 10;
  ASSERT_TRUE(TrainDenoiser(first, *fx.body, fx.basis, torch::kCPU, false).ok());
  const std::string checkpoint = first.out + "/" + kCheckpointFileName;

  TrainConfig tuned = first;
  tuned.out = TempDir("init_tuned");
  tuned.init = checkpoint;
  tuned.steps = 2;
  tuned.lr = 0;
  tuned.ema_decay = 1;
  tuned.seed = 7;
  ASSERT_TRUE(TrainDenoiser(tuned, *fx.body, fx.basis, torch::kCPU, false).ok());
  ModelBundle a = *LoadModelBundle(first.out + "/" + kBundleFileName, torch::kCPU);
  ModelBundle b = *LoadModelBundle(tuned.out + "/" + kBundleFileName, torch::kCPU);
  auto pa = a.stae->named_parameters(), pb = b.stae->named_parameters();
  for (const auto& p : pa) EXPECT_TRUE(torch::equal(p.value(), pb[p.key()])) << p.key();
  auto da = a.dynamic->named_parameters(), db = b.dynamic->named_parameters();
  for (const auto& p : da) EXPECT_TRUE(torch::equal(p.value(), db[p.key()])) << p.key();

  TrainConfig other = tuned;
  other.out = TempDir("init_other");
  other.model.feedforward = 48;
  const absl::Status refused = TrainDenoiser(other, *fx.body, fx.basis, torch::kCPU, false).status();
  EXPECT_EQ(refused.code(), absl::StatusCode::kFailedPrecondition) << refused;
  EXPECT_NE(refused.message().find(checkpoint), std::string::npos) << refused;
  EXPECT_NE(refused.message().find("has shape"), std::string::npos) << refused;
}

// Paraphrases of the captions (WordNet) widen the text encoder's vocabulary beyond the
// captions' own words, the same on every run; bad counts are refused.
TEST(Trainer, ParaphrasesAddWordsToTheVocabulary) {
  SMD_WORDNET_OR_SKIP(wordnet);
  const Fixture& fx = Shared();
  TrainConfig plain = TinyTrainConfig(TempDir("no_paraphrases"));
  plain.steps = 2;
  TrainConfig paraphrased = plain;
  paraphrased.out = TempDir("paraphrases");
  paraphrased.paraphrases = 2;
  ASSERT_TRUE(TrainDenoiser(plain, *fx.body, fx.basis, torch::kCPU, false).ok());
  ASSERT_TRUE(TrainDenoiser(paraphrased, *fx.body, fx.basis, torch::kCPU, false).ok());
  const ModelBundle a = *LoadModelBundle(plain.out + "/" + kBundleFileName, torch::kCPU);
  const ModelBundle b = *LoadModelBundle(paraphrased.out + "/" + kBundleFileName, torch::kCPU);
  EXPECT_GT(b.vocabulary.words().size(), a.vocabulary.words().size());
  for (const std::string& w : a.vocabulary.words()) {
    EXPECT_NE(std::find(b.vocabulary.words().begin(), b.vocabulary.words().end(), w), b.vocabulary.words().end()) << w;
  }
  TrainConfig again = paraphrased;
  again.out = TempDir("paraphrases_again");
  ASSERT_TRUE(TrainDenoiser(again, *fx.body, fx.basis, torch::kCPU, false).ok());
  EXPECT_EQ(LoadModelBundle(again.out + "/" + kBundleFileName, torch::kCPU)->vocabulary.words(), b.vocabulary.words());
  for (int bad : {-1, 9}) {
    TrainConfig c = paraphrased;
    c.paraphrases = bad;
    const absl::Status refused = ValidateTrainConfig(c);
    EXPECT_EQ(refused.code(), absl::StatusCode::kInvalidArgument) << bad;
    EXPECT_NE(refused.message().find("paraphrases"), std::string::npos) << refused;
  }
}

// A model trained with an external TorchScript text encoder carries it in its bundle and
// embeds texts through it.
TEST(Trainer, ExternalTextEncoderTravelsInTheBundle) {
  const Fixture& fx = Shared();
  TrainConfig c = TinyTrainConfig(TempDir("external_text"));
  c.steps = 5;
  c.external_text_encoder = c.out + ".text.pt";
  testing::SaveScriptedTextModule(c.external_text_encoder);
  absl::StatusOr<TrainReport> r = TrainDenoiser(c, *fx.body, fx.basis, torch::kCPU, false);
  ASSERT_TRUE(r.ok()) << r.status();
  std::filesystem::remove(c.external_text_encoder);  // the bundle must not need the file
  absl::StatusOr<ModelBundle> bundle = LoadModelBundle(r->bundle, torch::kCPU);
  ASSERT_TRUE(bundle.ok()) << bundle.status();
  ASSERT_NE(bundle->external_text, nullptr);
  EXPECT_EQ(bundle->config.external_text_dim, 4);
  MotionGenerator gen(&*bundle);
  torch::Tensor a = *gen.TextEmbedding("a person walks forward");
  torch::Tensor b = *gen.TextEmbedding("jump jump");
  EXPECT_EQ(a.size(0), bundle->config.latent);
  EXPECT_FALSE(torch::allclose(a, b));
}

// A run trained on a shifted noise schedule writes it into the bundle, so that sampling
// walks the schedule the model learned; a shift that makes no schedule is refused.
TEST(Trainer, WritesItsNoiseScheduleIntoTheBundle) {
  const Fixture& fx = Shared();
  TrainConfig c = TinyTrainConfig(TempDir("noise_shift"));
  c.steps = 2;
  c.noise_shift = 2.0;
  absl::StatusOr<TrainReport> r = TrainDenoiser(c, *fx.body, fx.basis, torch::kCPU, false);
  ASSERT_TRUE(r.ok()) << r.status();
  absl::StatusOr<ModelBundle> bundle = LoadModelBundle(r->bundle, torch::kCPU);
  ASSERT_TRUE(bundle.ok()) << bundle.status();
  EXPECT_EQ(bundle->noise_shift, 2.0);
  for (double bad : {0.0, -1.0, 1e-300, 1e300}) {
    c.noise_shift = bad;
    const absl::Status refused = ValidateTrainConfig(c);
    EXPECT_EQ(refused.code(), absl::StatusCode::kInvalidArgument) << bad;
    EXPECT_NE(refused.message().find("noise_shift"), std::string::npos) << refused;
  }
}

TEST(ShapeTrainer, WritesAModelThatLoads) {
  const Fixture& fx = Shared();
  absl::StatusOr<ShapeModel> m = LoadShapeModel(fx.shape_model, torch::kCPU);
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ(m->config.k, kK);
  std::string bytes = *ReadFileToString(fx.shape_model);
  bytes[bytes.size() / 3] ^= 1;
  const std::string broken = TempDir("broken") + ".smdshape";
  ASSERT_TRUE(WriteFileAtomically(broken, bytes).ok());
  EXPECT_EQ(LoadShapeModel(broken, torch::kCPU).status().code(), absl::StatusCode::kDataLoss);
}

}  // namespace
}  // namespace smd
