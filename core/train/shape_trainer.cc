#include "core/train/shape_trainer.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <random>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/data/dataset_format.h"
#include "core/data/progress.h"
#include "core/model/model_bundle.h"
#include "core/train/losses.h"
#include "core/train/motion_training_set.h"
#include "core/train/run_log.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"
#include "core/util/torch_status.h"
#include "spdlog/spdlog.h"

namespace smd {
namespace {

// Eq. 14 with the positive pair left out of the denominator; see the header.
torch::Tensor ContrastiveLoss(const torch::Tensor& z_t, const torch::Tensor& z_a, float tau) {
  const int64_t N = z_t.size(0);
  torch::Tensor a = torch::nn::functional::normalize(z_t, torch::nn::functional::NormalizeFuncOptions().dim(1));
  torch::Tensor all = torch::nn::functional::normalize(torch::cat({z_t, z_a}, 0),
                                                       torch::nn::functional::NormalizeFuncOptions().dim(1));
  torch::Tensor b = all.slice(0, N);
  torch::Tensor positive = (a * b).sum(1) / tau;              // [N]
  torch::Tensor sim = a.matmul(all.t()) / tau;                // [N, 2N]
  torch::Tensor body = torch::arange(N, z_t.options().dtype(torch::kInt64)).repeat({2});
  torch::Tensor same = body.unsqueeze(0).eq(torch::arange(N, body.options()).unsqueeze(1));
  torch::Tensor negatives = sim.masked_fill(same, -std::numeric_limits<float>::infinity());
  return (torch::logsumexp(negatives, 1) - positive).mean();
}

// Per-vertex squared error (m^2) of decoded coefficients [B, k, 3] against the T-pose's,
// by Parseval: the denoiser's canonical-mesh loss with each mesh as a one-frame motion.
torch::Tensor MeshLoss(const torch::Tensor& decoded, const torch::Tensor& tpose, int num_vertices) {
  torch::Tensor one_frame = torch::ones({decoded.size(0), 1}, decoded.options().dtype(torch::kBool));
  return CanonicalMeshLoss(decoded.unsqueeze(1), tpose.unsqueeze(1), one_frame, num_vertices);
}

// A random posed mesh [k, 3] of `subject`: a random frame of one of its windows, or one of
// its stored posed meshes if it has no windows.
torch::Tensor RandomPose(const MotionTrainingSet& set, const TrainingSubject& subject,
                         const std::vector<int>& windows, std::mt19937_64& rng) {
  if (windows.empty()) {
    return subject.posed[std::uniform_int_distribution<int64_t>(0, subject.posed.size(0) - 1)(rng)];
  }
  const torch::Tensor& rows =
      set.samples()[windows[std::uniform_int_distribution<size_t>(0, windows.size() - 1)(rng)]].rows;
  const int64_t frame = std::uniform_int_distribution<int64_t>(0, rows.size(0) - 1)(rng);
  return rows[frame].slice(0, 0, set.k());
}

// The held-out subjects, each with frames of its own windows (every 20th, at most 12)
// after its stored posed meshes, so that validation measures invariance to the poses of
// motion and not only to the stored ones.
absl::StatusOr<std::vector<TrainingSubject>> HeldOutSubjects(const Dataset& dataset, int k) {
  SMD_ASSIGN_OR_RETURN(MotionTrainingSet set, MotionTrainingSet::Load(dataset, "val", k));
  std::vector<TrainingSubject> subjects = set.subjects();
  std::vector<std::vector<torch::Tensor>> frames(subjects.size());
  for (const TrainingSample& sample : set.samples()) {
    std::vector<torch::Tensor>& f = frames[sample.subject];
    for (int64_t i = 0; i < sample.rows.size(0) && f.size() < 12; i += 20) {
      f.push_back(sample.rows[i].slice(0, 0, k));
    }
  }
  for (size_t i = 0; i < subjects.size(); ++i) {
    if (!frames[i].empty()) subjects[i].posed = torch::cat({subjects[i].posed, torch::stack(frames[i])});
  }
  return subjects;
}

struct Evaluation {
  double reconstruction_mm = 0, same = 0, other = 0;
};

// Held-out subjects: T-pose reconstruction from each posed mesh (RMS vertex error, mm), and
// embedding distances between two poses of a body (its first and last posed mesh) and
// between bodies.
Evaluation Evaluate(ShapeModel& model, const std::vector<TrainingSubject>& subjects,
                    int num_vertices, const torch::Device& device) {
  torch::NoGradGuard no_grad;
  model.net->eval();
  Evaluation e;
  std::vector<torch::Tensor> first, second;
  double error = 0;
  int64_t meshes = 0;
  for (const TrainingSubject& s : subjects) {
    torch::Tensor posed = s.posed.to(device);
    torch::Tensor tpose = s.tpose.to(device);
    torch::Tensor z = model.Embed(posed);
    torch::Tensor out = model.Decode(z);
    error += (out - tpose).square().sum({1, 2}).div(num_vertices).sqrt().sum().item<double>();
    meshes += posed.size(0);
    first.push_back(z[0]);
    second.push_back(z[posed.size(0) - 1]);
  }
  e.reconstruction_mm = 1000.0 * error / std::max<int64_t>(1, meshes);
  torch::Tensor a = torch::stack(first), b = torch::stack(second);
  e.same = (a - b).norm(2, 1).mean().item<double>();
  const int64_t n = a.size(0);
  if (n > 1) e.other = (a - a.roll(1, 0)).norm(2, 1).mean().item<double>();
  model.net->train();
  return e;
}

}  // namespace

absl::StatusOr<ShapeTrainReport> TrainShapeModel(const ShapeTrainConfig& c,
                                                 const c10::Device& device, bool show_progress) {
  SMD_RETURN_IF_ERROR(ValidateShapeTrainConfig(c));
  SMD_ASSIGN_OR_RETURN(Dataset dataset, OpenDataset(c.dataset));
  const DatasetManifest& m = dataset.manifest();
  // The posed meshes are every frame of the subjects' training windows, not only the few
  // the dataset keeps per subject (4 by default): from those 640 poses alone the encoder
  // gave one body in an unfamiliar pose another identity, and generated motions are
  // nothing but unfamiliar poses.
  SMD_ASSIGN_OR_RETURN(MotionTrainingSet train_set,
                       MotionTrainingSet::Load(dataset, "train", c.model.k));
  const std::vector<TrainingSubject>& train = train_set.subjects();
  std::vector<std::vector<int>> windows_of(train.size());
  for (size_t i = 0; i < train_set.samples().size(); ++i) {
    windows_of[train_set.samples()[i].subject].push_back(static_cast<int>(i));
  }
  absl::StatusOr<std::vector<TrainingSubject>> val = HeldOutSubjects(dataset, c.model.k);
  if (!val.ok()) val = train;  // tiny datasets: evaluate on the training subjects
  SMD_ASSIGN_OR_RETURN(NormalizationStats stats, dataset.ReadStats());
  std::filesystem::create_directories(c.out);
  SMD_RETURN_IF_ERROR(WriteFileAtomically(c.out + "/config.json", ShapeTrainConfigToJson(c) + "\n"));
  spdlog::info("shape autoencoder on {} train and {} held-out subjects of {}", train.size(),
               val->size(), c.dataset);

  ShapeModel model;
  model.config = c.model;
  model.body_model_id = m.body_model_id;
  model.topology_hash = m.basis_topology_hash;
  {
    torch::Tensor mean = torch::from_blob(stats.mean.data(), {stats.k + 2, 3}, torch::kFloat32);
    torch::Tensor std = torch::from_blob(stats.std.data(), {stats.k + 2, 3}, torch::kFloat32);
    model.mean = mean.slice(0, 0, c.model.k).clone().to(device);
    model.std = std.slice(0, 0, c.model.k).clone().to(device);
  }
  torch::manual_seed(c.seed);
  model.net = ShapeAutoencoder(c.model);
  model.net->to(device);
  torch::optim::Adam opt(model.net->parameters(), torch::optim::AdamOptions(c.lr));
  SMD_ASSIGN_OR_RETURN(MetricsLog log, MetricsLog::Open(c.out + "/metrics.jsonl", 0));

  const int N = std::min<int>(c.bodies_per_batch, static_cast<int>(train.size()));
  if (N < 2) return absl::FailedPreconditionError("shape training needs at least 2 subjects");
  ProgressBar bar({.total = c.steps, .unit = "steps", .label = "train-shape", .enabled = show_progress});
  ShapeTrainReport report;
  std::vector<int> order(train.size());
  std::iota(order.begin(), order.end(), 0);
  SMD_RETURN_IF_ERROR(TorchCall("shape training", [&] {
    for (int64_t step = 0; step < c.steps; ++step) {
      std::mt19937_64 rng(StepSeed(c.seed, step));
      std::shuffle(order.begin(), order.end(), rng);
      std::vector<torch::Tensor> tposes, poses;
      for (int i = 0; i < N; ++i) {
        const TrainingSubject& s = train[order[i]];
        tposes.push_back(s.tpose);
        poses.push_back(RandomPose(train_set, s, windows_of[order[i]], rng));
      }
      torch::Tensor tpose = torch::stack(tposes).to(device), posed = torch::stack(poses).to(device);
      const double progress = static_cast<double>(step) / c.steps;
      for (auto& group : opt.param_groups()) {
        group.options().set_lr(c.lr * (0.05 + 0.95 * 0.5 * (1 + std::cos(M_PI * progress))));
      }
      torch::Tensor z_t = model.net->Encode((tpose - model.mean) / model.std);
      torch::Tensor z_a = model.net->Encode((posed - model.mean) / model.std);
      torch::Tensor mesh = 0.5 * (MeshLoss(model.Decode(z_t), tpose, m.num_vertices) +
                                  MeshLoss(model.Decode(z_a), tpose, m.num_vertices));
      torch::Tensor contrast = ContrastiveLoss(z_t, z_a, c.temperature);
      torch::Tensor loss = c.mesh_weight * mesh + c.contrast_weight * contrast;
      opt.zero_grad();
      loss.backward();
      opt.step();
      bar.Add(1);
      const int64_t done = step + 1;
      if (done % c.log_every == 0 || done == c.steps) {
        nlohmann::json j = {{"step", done}, {"loss", loss.item<double>()},
                            {"mesh", mesh.item<double>()}, {"contrast", contrast.item<double>()}};
        if (done % (10 * c.log_every) == 0 || done == c.steps) {
          Evaluation e = Evaluate(model, *val, m.num_vertices, device);
          j["val_reconstruction_mm"] = e.reconstruction_mm;
          j["val_same_body_distance"] = e.same;
          j["val_other_body_distance"] = e.other;
          report.reconstruction_mm = e.reconstruction_mm;
          report.same_body_distance = e.same;
          report.other_body_distance = e.other;
        }
        log.Write(j.dump());
        bar.SetDetail(absl::StrFormat("loss %.4f (mesh %.2e contrast %.3f)", loss.item<double>(),
                                      mesh.item<double>(), contrast.item<double>()));
      }
    }
  }));
  bar.Finish();
  model.net->eval();
  report.steps = c.steps;
  report.model = c.out + "/" + kShapeModelFileName;
  SMD_RETURN_IF_ERROR(SaveShapeModel(model, report.model));
  spdlog::info("wrote {}: held-out T-pose error {:.2f} mm, embedding distance same body {:.3f} "
               "vs other bodies {:.3f}", report.model, report.reconstruction_mm,
               report.same_body_distance, report.other_body_distance);
  return report;
}

}  // namespace smd
