// `smd eval motion`: how good a model's motions are in the terms text-to-motion work uses
// (Guo et al. 2022; the paper's Tables 2 and 3), scored by smd's own evaluator
// (core/eval/evaluator_file.h), beside the physical metrics, joint dynamics, shape
// consistency and ground speed, with the same numbers for real motion as the ceiling.
//
//   smd eval motion --model models/smd-default.smdmodel
//   smd eval motion --model old.smdmodel --model new.smdmodel   # both in one table
//   smd eval motion --sampler ddim-20 --sampler ddim-50 --grid-dynamic 1,2.5 --grid-shape 0,1 --html out/eval.html
//
// What it generates: for every test clip of the procedural library (subjects the evaluator
// and the dataset's train split never saw; core/eval/eval_clips.h), and with --bvh-dir of
// real capture (performers held out the same way), one motion from its
// caption and one from its action, for its body (a T-pose target of the clip's shape), and
// for the first --mm-texts captions --mm-generations motions each (MultiModality). All
// motions are --frames long, real clips cut to the same length. Each draw uses new seeds and
// the next caption of each clip; the metrics' 95 % intervals are over the draws.
//
// With several --model, every model is scored on the same clips, bodies, texts and seeds,
// its rows labelled with its file's name; Real (and the shape of the first) is computed once.
//
// Real is the test split scored as if it were generated: FID against the train split, its
// captions for R-precision, the classifier on its clips. Seeds are fixed: the same flags
// give the same numbers.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "core/body/body_forward.h"
#include "core/body/poses.h"
#include "core/body/procedural_body.h"
#include "core/data/progress.h"
#include "core/eval/clip_features.h"
#include "core/eval/eval_clips.h"
#include "core/eval/evaluator_file.h"
#include "core/eval/ground_speed.h"
#include "core/eval/joint_dynamics.h"
#include "core/eval/physical_metrics.h"
#include "core/eval/shape_consistency.h"
#include "core/model/model_bundle.h"
#include "core/model/motion_generator.h"
#include "core/util/device.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"
#include "spdlog/spdlog.h"
#include "tools/smd/capture_sources.h"
#include "tools/smd/commands.h"
#include "tools/smd/eval_motion_report.h"

namespace smd::tools {
namespace {

using Clock = std::chrono::steady_clock;

struct EvalMotionArgs {
  std::vector<std::string> models;  // empty: models/smd-default.smdmodel
  std::string evaluator = "models/smd-evaluator.smdeval";
  std::vector<std::string> samplers;  // "ddim-50"; empty: the bundle's default
  std::vector<float> grid_dynamic, grid_shape;
  int motions = 128;
  int repeats = 3;
  int frames = 60;
  int subjects = 100;
  int mm_texts = 8, mm_generations = 4;
  int batch = 16;
  uint32_t seed = 1;
  std::string prompts, json, html;
  CaptureArgs capture;  // real capture clips of held-out performers, added to the test set
  std::string device = "cpu";
  bool no_progress = false;
};

struct Config {
  SamplerSpec sampler;
  GuidanceScales guidance;
  std::string Label() const {
    return absl::StrFormat("%s-%d s_d %g s_s %g", SamplerKindName(sampler.kind), sampler.steps, guidance.dynamic,
                           guidance.shape);
  }
};

absl::StatusOr<SamplerSpec> ParseSampler(const std::string& text) {
  const std::vector<std::string> parts = absl::StrSplit(text, '-');
  int steps = 0;
  if (parts.size() != 2 || !absl::SimpleAtoi(parts[1], &steps)) {
    return absl::InvalidArgumentError(absl::StrCat("--sampler: \"", text, "\" is not SAMPLER-STEPS, e.g. ddim-50"));
  }
  absl::StatusOr<SamplerKind> kind = ParseSamplerKind(parts[0]);
  if (!kind.ok()) return absl::InvalidArgumentError(absl::StrCat("--sampler: ", kind.status().message()));
  return SamplerSpec{*kind, steps};
}

// The configurations to score: each --sampler at the bundle's guidance, then the grid of
// --grid-dynamic x --grid-shape at the first sampler; repeated ones once.
absl::StatusOr<std::vector<Config>> Configs(const EvalMotionArgs& args, const ModelBundle& bundle) {
  std::vector<SamplerSpec> samplers;
  for (const std::string& s : args.samplers) {
    SMD_ASSIGN_OR_RETURN(SamplerSpec spec, ParseSampler(s));
    samplers.push_back(spec);
  }
  if (samplers.empty()) samplers.push_back(bundle.defaults.sampler);
  std::vector<Config> configs;
  auto add = [&](Config c) {
    for (const Config& o : configs) {
      if (o.Label() == c.Label()) return;
    }
    configs.push_back(c);
  };
  for (const SamplerSpec& s : samplers) add({s, bundle.defaults.guidance});
  if (args.grid_dynamic.empty() != args.grid_shape.empty()) {
    return absl::InvalidArgumentError("--grid-dynamic and --grid-shape go together");
  }
  for (float d : args.grid_dynamic) {
    for (float s : args.grid_shape) add({samplers[0], {d, s}});
  }
  return configs;
}

// A --prompts line: the text, and the action it describes when the line says so.
struct Prompt {
  std::string action;  // empty: none given
  std::string text;
};

// One prompt per line, "TEXT" or "ACTION<TAB>TEXT"; '#' starts a comment line. The actions
// must be the evaluator's, whose classifier scores the motions against them.
absl::StatusOr<std::vector<Prompt>> ReadPrompts(const std::string& path, const std::vector<std::string>& actions) {
  SMD_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  std::vector<Prompt> prompts;
  int number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++number;
    line = absl::StripAsciiWhitespace(line);
    if (line.empty() || line[0] == '#') continue;
    Prompt p;
    if (size_t tab = line.find('\t'); tab != absl::string_view::npos) {
      p.action = std::string(absl::StripAsciiWhitespace(line.substr(0, tab)));
      line = absl::StripAsciiWhitespace(line.substr(tab + 1));
      if (std::find(actions.begin(), actions.end(), p.action) == actions.end()) {
        return absl::InvalidArgumentError(absl::StrCat(path, ":", number, ": \"", p.action,
                                                       "\" is not an action of the evaluator (",
                                                       absl::StrJoin(actions, ", "), ")"));
      }
    }
    if (line.empty()) return absl::InvalidArgumentError(absl::StrCat(path, ":", number, ": no text after the action"));
    p.text = std::string(line);
    prompts.push_back(std::move(p));
  }
  if (prompts.empty()) return absl::InvalidArgumentError(absl::StrCat(path, ": no prompts (one per line)"));
  return prompts;
}

// One motion to generate.
struct Request {
  torch::Tensor dynamic, shape;  // [latent], [shape_dim]
  uint64_t seed = 0;
};

absl::StatusOr<std::vector<torch::Tensor>> GenerateAll(MotionGenerator& generator, const std::vector<Request>& requests,
                                                       const GenerateOptions& options, int batch, ProgressBar& bar) {
  std::vector<torch::Tensor> out;
  for (size_t first = 0; first < requests.size(); first += static_cast<size_t>(batch)) {
    const size_t last = std::min(requests.size(), first + static_cast<size_t>(batch));
    std::vector<torch::Tensor> dynamic, shape;
    std::vector<uint64_t> seeds;
    for (size_t i = first; i < last; ++i) {
      dynamic.push_back(requests[i].dynamic);
      shape.push_back(requests[i].shape);
      seeds.push_back(requests[i].seed);
    }
    SMD_ASSIGN_OR_RETURN(std::vector<torch::Tensor> x0,
                         generator.GenerateBatch(torch::stack(dynamic), torch::stack(shape), options, seeds));
    for (torch::Tensor& x : x0) out.push_back(std::move(x));
    bar.Add(static_cast<int64_t>(last - first));
  }
  return out;
}

// What every motion of a row adds, real or generated.
struct Pooled {
  double penetration = 0, floating = 0, skating = 0;
  int count = 0;
  JointDynamics dynamics;
  std::map<std::string, std::pair<double, int>> speed;      // action -> (sum, count)
  std::map<std::string, std::pair<int, int>> recognised;  // action -> (correct, count)
  absl::Status Add(const PhysicalMetrics& m, const FeatureRows& joints, double fps) {
    penetration += m.penetration_mm;
    floating += m.floating_mm;
    skating += m.skating_mm;
    ++count;
    return dynamics.Add(joints, fps);
  }
  void Fill(MotionEvalRow* row) const {
    const double n = std::max(1, count);
    row->penetration_mm = penetration / n;
    row->floating_mm = floating / n;
    row->skating_mm = skating / n;
    row->dynamics = dynamics.Summary();
    for (const auto& [a, s] : speed) row->ground_speed[a] = s.first / std::max(1, s.second);
    for (const auto& [a, c] : recognised) row->action_accuracy[a] = static_cast<double>(c.first) / std::max(1, c.second);
  }
};

// The learnt metrics of one draw.
struct Draw {
  double fid = NAN, top[3] = {NAN, NAN, NAN}, mm_dist = NAN, diversity = NAN, multimodality = NAN, accuracy = NAN,
         action_fid = NAN, text_accuracy = NAN;
};

Interval Over(const std::vector<Draw>& draws, double Draw::*field) {
  std::vector<double> v;
  for (const Draw& d : draws) v.push_back(d.*field);
  return ConfidenceInterval(v);
}
Interval OverTop(const std::vector<Draw>& draws, int k) {
  std::vector<double> v;
  for (const Draw& d : draws) v.push_back(d.top[k]);
  return ConfidenceInterval(v);
}

void FillDraws(const std::vector<Draw>& draws, MotionEvalRow* row) {
  row->fid = Over(draws, &Draw::fid);
  row->top1 = OverTop(draws, 0);
  row->top2 = OverTop(draws, 1);
  row->top3 = OverTop(draws, 2);
  row->mm_dist = Over(draws, &Draw::mm_dist);
  row->diversity = Over(draws, &Draw::diversity);
  row->multimodality = Over(draws, &Draw::multimodality);
  row->accuracy = Over(draws, &Draw::accuracy);
  row->action_fid = Over(draws, &Draw::action_fid);
  row->text_accuracy = Over(draws, &Draw::text_accuracy);
}

// A row's figures from its draws, its pooled motions and its shape consistency.
void FinishRow(const std::vector<Draw>& draws, const Pooled& pooled, const ShapeConsistencyMeter& meter,
               MotionEvalRow* row) {
  FillDraws(draws, row);
  pooled.Fill(row);
  const ShapeConsistency sc = meter.Result();
  row->shape_within_mm = sc.within_mm.mean;
  row->shape_target_mm = sc.target_mm.mean;
}

// R-precision, MM-Dist and Diversity of motions against their texts (R-precision NaN with
// fewer than 32 pairs: it needs one whole batch).
absl::Status TextMetrics(const Embeddings& motions, const Embeddings& texts, uint32_t seed, Draw* d) {
  if (motions.rows() >= 32) {
    SMD_ASSIGN_OR_RETURN(RetrievalPrecision r, RetrievalPrecisionOf(motions, texts, 32, seed));
    for (int k = 0; k < 3; ++k) d->top[k] = r.top[k];
  }
  SMD_ASSIGN_OR_RETURN(d->mm_dist, MatchingDistance(motions, texts));
  SMD_ASSIGN_OR_RETURN(d->diversity, Diversity(motions, std::min<int>(300, static_cast<int>(motions.rows())), seed));
  return absl::OkStatus();
}

std::vector<std::string> ActionsOf(const std::vector<const EvalClip*>& clips) {
  std::vector<std::string> out;
  for (const EvalClip* c : clips) out.push_back(c->action);
  return out;
}

// Classifier accuracy of embeddings against the actions they should show (an action the
// evaluator does not know, or none, is not counted), counted per action into `pooled`
// when given.
double Recognition(MotionEvaluator& e, const torch::Tensor& embeddings, const std::vector<std::string>& actions,
                   Pooled* pooled) {
  const torch::Tensor predicted = e.Classify(embeddings).to(torch::kCPU);
  int correct = 0, labelled = 0;
  for (size_t i = 0; i < actions.size(); ++i) {
    auto it = std::find(e.action_names.begin(), e.action_names.end(), actions[i]);
    if (it == e.action_names.end()) continue;
    const bool ok = predicted[static_cast<int64_t>(i)].item<int64_t>() == it - e.action_names.begin();
    correct += ok;
    ++labelled;
    if (pooled != nullptr) {
      auto& c = pooled->recognised[actions[i]];
      c.first += ok;
      ++c.second;
    }
  }
  return labelled == 0 ? NAN : static_cast<double>(correct) / labelled;
}

absl::Status Run(const EvalMotionArgs& args) {
  if (args.motions < 32 || args.repeats < 1 || args.batch < 1 || args.mm_texts < 0 || args.mm_generations < 2) {
    return absl::InvalidArgumentError(
        "--motions must be >= 32 (one R-precision batch), --repeats and --batch >= 1, --mm-generations >= 2");
  }
  SMD_ASSIGN_OR_RETURN(c10::Device device, ParseDevice(args.device));
  const std::vector<std::string> models =
      args.models.empty() ? std::vector<std::string>{"models/smd-default.smdmodel"} : args.models;
  // The first model's body, basis and shape encoder set up the clips and the Real row.
  SMD_ASSIGN_OR_RETURN(ModelBundle bundle, LoadModelBundle(models[0], device));
  SMD_ASSIGN_OR_RETURN(MotionEvaluator evaluator, LoadMotionEvaluator(args.evaluator, device));
  SMD_ASSIGN_OR_RETURN(BodyModel body, BuildProceduralBody());
  if (body.id != bundle.body.body_model_id) {
    return absl::FailedPreconditionError(absl::StrCat("smd eval motion scores on the procedural body; this model is for \"",
                                                      bundle.body.body_model_id, "\""));
  }
  SMD_RETURN_IF_ERROR(CheckBundleTopology(bundle, body.TemplateMesh()));
  std::vector<Prompt> prompts;
  if (!args.prompts.empty()) {
    SMD_ASSIGN_OR_RETURN(prompts, ReadPrompts(args.prompts, evaluator.action_names));
  }
  SMD_ASSIGN_OR_RETURN(BodyModelTensors tensors, BodyModelTensors::Create(body, c10::Device(c10::kCPU)));

  // The real clips: the test split (what is generated for, and scored against) and as many
  // of the train split (what Real's FID is taken against).
  const EvalModelBody model_body{bundle.basis, {bundle.body.left_foot, bundle.body.right_foot}};
  EvalClipOptions clip_options{.subjects = args.subjects, .frames = args.frames, .max_clips = args.motions};
  spdlog::info("reading the test and train splits of the procedural library ({} subjects)", args.subjects);
  SMD_ASSIGN_OR_RETURN(std::vector<EvalClip> test, ProceduralEvalClips(body, tensors, evaluator.skeleton, Split::kTest,
                                                                      clip_options, &model_body));
  clip_options.max_clips = static_cast<int>(test.size());
  SMD_ASSIGN_OR_RETURN(std::vector<EvalClip> train, ProceduralEvalClips(body, tensors, evaluator.skeleton,
                                                                       Split::kTrain, clip_options));
  // Real capture: its test performers' clips join the test set, and as many of its train
  // split's join the train set, so that Real's FID compares like with like.
  int capture_test_clips = 0;
  SMD_ASSIGN_OR_RETURN(std::vector<std::unique_ptr<MotionSource>> capture, OpenCaptureSources(body, args.capture));
  for (const auto& source : capture) {
    spdlog::info("reading the test and train splits of {} real capture clips", source->num_clips());
    SMD_ASSIGN_OR_RETURN(EvalClipSplits clips,
                         SourceEvalClips(*source, body, tensors, evaluator.skeleton, args.frames, &model_body));
    capture_test_clips += static_cast<int>(clips.test.size());
    for (EvalClip& c : clips.test) test.push_back(std::move(c));
    for (EvalClip& c : clips.train) train.push_back(std::move(c));
  }
  if (test.size() < 32) {
    return absl::FailedPreconditionError(absl::StrCat("only ", test.size(), " test clips of ", args.frames,
                                                      " frames; raise --subjects"));
  }
  std::vector<FeatureRows> test_features, train_features;
  for (const EvalClip& c : test) test_features.push_back(c.features);
  for (const EvalClip& c : train) train_features.push_back(c.features);
  const torch::Tensor test_embedding = evaluator.EmbedFeatureRows(test_features);
  const Embeddings real_test = ToEmbeddings(test_embedding);
  const Embeddings real_train = ToEmbeddings(evaluator.EmbedFeatureRows(train_features));
  // The clips each part of a draw generates for: text (all), action (those whose action the
  // model knows), MultiModality (the first mm_texts).
  std::vector<const EvalClip*> all, with_action;
  for (const EvalClip& c : test) {
    all.push_back(&c);
    if (FindAction(bundle, c.action).ok()) with_action.push_back(&c);
  }
  // Real's embeddings of the clips in with_action, against which action FID is taken.
  Embeddings real_action(static_cast<Eigen::Index>(with_action.size()), real_test.cols());
  for (size_t i = 0; i < with_action.size(); ++i) {
    real_action.row(static_cast<Eigen::Index>(i)) = real_test.row(with_action[i] - test.data());
  }

  MotionEvalReport report;
  report.model = absl::StrJoin(models, ", ");
  report.evaluator = args.evaluator;
  report.text_source = prompts.empty() ? "the test clips' captions" : args.prompts;
  report.frames = args.frames;
  report.test_clips = static_cast<int>(test.size());
  report.capture_test_clips = capture_test_clips;
  report.train_clips = static_cast<int>(train.size());
  report.repeats = args.repeats;

  // The bodies: each test clip's shape in a T-pose, and pelvis-centred for shape consistency.
  std::vector<Vertices> targets;
  std::vector<torch::Tensor> centred_targets;
  for (const EvalClip& c : test) {
    SMD_ASSIGN_OR_RETURN(Vertices t, PoseVertices(tensors, c.shape, TPose(body.num_joints())));
    torch::Tensor v = torch::from_blob(t.data(), {t.rows(), 3}, torch::kFloat32).clone().to(device);
    centred_targets.push_back(v - bundle.body.joint_regressor[0].matmul(v));
    targets.push_back(std::move(t));
  }

  // Real.
  {
    MotionEvalRow row;
    row.label = "Real";
    row.real = true;
    row.motions = static_cast<int>(test.size());
    Pooled pooled;
    ShapeConsistencyMeter meter(&bundle.shape, bundle.basis);
    SMD_ASSIGN_OR_RETURN(const double fid, FrechetDistance(real_test, real_train));
    std::vector<Draw> draws(static_cast<size_t>(args.repeats));
    for (int r = 0; r < args.repeats; ++r) {
      std::vector<std::string> captions;
      for (const EvalClip& c : test) captions.push_back(c.captions[static_cast<size_t>(r) % c.captions.size()]);
      Draw& d = draws[static_cast<size_t>(r)];
      d.fid = fid;
      SMD_RETURN_IF_ERROR(TextMetrics(real_test, ToEmbeddings(evaluator.EmbedTexts(captions)), args.seed + r, &d));
      d.accuracy = Recognition(evaluator, test_embedding, ActionsOf(all), r == 0 ? &pooled : nullptr);
      d.text_accuracy = d.accuracy;  // the clips are their own motions
      d.action_fid = d.fid;
    }
    for (size_t i = 0; i < test.size(); ++i) {
      const EvalClip& c = test[i];
      SMD_RETURN_IF_ERROR(pooled.Add(c.physical, c.joints, c.fps));
      auto& s = pooled.speed[c.action];
      s.first += c.ground_speed;
      ++s.second;
      meter.Add(c.coefficients.to(device), centred_targets[i]);
    }
    FinishRow(draws, pooled, meter, &row);
    report.rows.push_back(std::move(row));
  }

  // What does not depend on the model (every model has the first one's k and actions).
  std::vector<std::string> action_names;
  for (const EvalClip* c : with_action) action_names.push_back(c->action);
  const int k = bundle.config.k;
  const int mm_texts = std::min<int>(args.mm_texts, static_cast<int>(test.size()));

  // Every model in turn, on the same clips, bodies, texts and seeds.
  for (size_t model_index = 0; model_index < models.size(); ++model_index) {
    ModelBundle other;
    if (model_index > 0) {
      SMD_ASSIGN_OR_RETURN(other, LoadModelBundle(models[model_index], device));
      if (other.body.body_model_id != bundle.body.body_model_id || other.config.k != bundle.config.k ||
          other.action_names != bundle.action_names) {
        return absl::FailedPreconditionError(absl::StrCat(models[model_index], ": a model scored beside ", models[0],
                                                          " must have the same body, k and actions"));
      }
    }
    ModelBundle& scored = model_index == 0 ? bundle : other;
    const std::string prefix =
        models.size() > 1 ? std::filesystem::path(models[model_index]).stem().string() + " " : "";
    SMD_ASSIGN_OR_RETURN(std::vector<Config> configs, Configs(args, scored));
    // The generator's inputs for the bodies: each test clip's shape in a T-pose, embedded once.
    MotionGenerator generator(&scored);
    SMD_ASSIGN_OR_RETURN(torch::Tensor shapes, generator.ShapeEmbeddings(targets));
    SMD_ASSIGN_OR_RETURN(torch::Tensor action_dynamic,
                         with_action.empty() ? absl::StatusOr<torch::Tensor>(torch::Tensor())
                                             : generator.ActionEmbeddings(action_names));

    for (const Config& config : configs) {
      MotionEvalRow row;
      row.label = prefix + config.Label();
      row.sampler = SamplerKindName(config.sampler.kind);
      row.steps = config.sampler.steps;
      row.guidance_dynamic = config.guidance.dynamic;
      row.guidance_shape = config.guidance.shape;
      row.has_multimodality = mm_texts > 0;
      GenerateOptions options = DefaultGenerateOptions(scored);
      options.frames = args.frames;
      options.sampler = config.sampler;
      options.guidance = config.guidance;
      Pooled pooled;
      ShapeConsistencyMeter meter(&scored.shape, scored.basis);
      std::vector<Draw> draws(static_cast<size_t>(args.repeats));
      const int64_t per_draw = (prompts.empty() ? static_cast<int64_t>(test.size()) : static_cast<int64_t>(prompts.size())) +
                               static_cast<int64_t>(with_action.size()) + int64_t{mm_texts} * args.mm_generations;
      row.motions = static_cast<int>(per_draw);
      ProgressBar bar({.total = per_draw * args.repeats, .unit = "motions", .label = row.label,
                       .enabled = !args.no_progress});
      for (int r = 0; r < args.repeats; ++r) {
        Draw& d = draws[static_cast<size_t>(r)];
        const uint64_t base = uint64_t{args.seed} * 1000003u + uint64_t(r) * 100003u;
        // Texts: each clip's next caption, or the prompts on the test bodies in turn.
        std::vector<std::string> texts, text_actions;
        std::vector<int> text_body;
        if (prompts.empty()) {
          for (size_t i = 0; i < test.size(); ++i) {
            texts.push_back(test[i].captions[static_cast<size_t>(r) % test[i].captions.size()]);
            text_actions.push_back(test[i].action);
            text_body.push_back(static_cast<int>(i));
          }
        } else {
          for (size_t i = 0; i < prompts.size(); ++i) {
            texts.push_back(prompts[i].text);
            text_actions.push_back(prompts[i].action);
            text_body.push_back(static_cast<int>((i + static_cast<size_t>(r)) % test.size()));
          }
        }
        SMD_ASSIGN_OR_RETURN(torch::Tensor text_dynamic, generator.TextEmbeddings(texts));
        std::vector<Request> requests;
        for (size_t i = 0; i < texts.size(); ++i) {
          requests.push_back({text_dynamic[static_cast<int64_t>(i)], shapes[text_body[i]], base + i});
        }
        for (size_t i = 0; i < with_action.size(); ++i) {
          const int64_t body_row = with_action[i] - test.data();
          requests.push_back({action_dynamic[static_cast<int64_t>(i)], shapes[body_row], base + 30000 + i});
        }
        for (int t = 0; t < mm_texts; ++t) {
          for (int g = 0; g < args.mm_generations; ++g) {
            requests.push_back({text_dynamic[t], shapes[text_body[static_cast<size_t>(t)]],
                                base + 60000 + static_cast<uint64_t>(t * args.mm_generations + g)});
          }
        }
        const Clock::time_point start = Clock::now();
        SMD_ASSIGN_OR_RETURN(std::vector<torch::Tensor> x0, GenerateAll(generator, requests, options, args.batch, bar));
        const Clock::time_point generated = Clock::now();
        row.generation_seconds += std::chrono::duration<double>(generated - start).count();

        // Features and what every motion adds; the bodies are the requests' targets.
        std::vector<FeatureRows> features;
        for (size_t i = 0; i < x0.size(); ++i) {
          const MeshMotion m = ToMeshMotion(scored, x0[i]);
          SMD_ASSIGN_OR_RETURN(FeatureRows f, MeshMotionFeatures(m, evaluator.skeleton, row.label));
          features.push_back(std::move(f));
          SMD_ASSIGN_OR_RETURN(PhysicalMetrics p, ComputePhysicalMetrics(m.vertices, m.num_vertices(), model_body.feet));
          SMD_RETURN_IF_ERROR(pooled.Add(p, m.joints, m.fps));
          int body_row;
          if (i < texts.size()) {
            body_row = text_body[i];
          } else if (i < texts.size() + with_action.size()) {
            const EvalClip* c = with_action[i - texts.size()];
            body_row = static_cast<int>(c - test.data());
            auto& s = pooled.speed[c->action];
            s.first += GroundSpeed(m.root_translation, m.fps);
            ++s.second;
          } else {
            body_row = text_body[(i - texts.size() - with_action.size()) / static_cast<size_t>(args.mm_generations)];
          }
          meter.Add(x0[i].slice(1, 0, k), centred_targets[static_cast<size_t>(body_row)]);
        }
        const torch::Tensor z = evaluator.EmbedFeatureRows(features);
        const int64_t n_text = static_cast<int64_t>(texts.size()), n_action = static_cast<int64_t>(with_action.size());
        const Embeddings text_motions = ToEmbeddings(z.slice(0, 0, n_text));
        SMD_ASSIGN_OR_RETURN(d.fid, FrechetDistance(text_motions, real_test));
        SMD_RETURN_IF_ERROR(TextMetrics(text_motions, ToEmbeddings(evaluator.EmbedTexts(texts)), args.seed + r, &d));
        d.text_accuracy = Recognition(evaluator, z.slice(0, 0, n_text), text_actions, nullptr);
        if (n_action >= 2) {
          const torch::Tensor za = z.slice(0, n_text, n_text + n_action);
          d.accuracy = Recognition(evaluator, za, ActionsOf(with_action), &pooled);
          SMD_ASSIGN_OR_RETURN(d.action_fid, FrechetDistance(ToEmbeddings(za), real_action));
        }
        if (mm_texts > 0) {
          std::vector<Embeddings> per_text;
          for (int t = 0; t < mm_texts; ++t) {
            const int64_t from = n_text + n_action + int64_t{t} * args.mm_generations;
            per_text.push_back(ToEmbeddings(z.slice(0, from, from + args.mm_generations)));
          }
          SMD_ASSIGN_OR_RETURN(d.multimodality, MultiModality(per_text, 10, args.seed + r));
        }
        row.evaluation_seconds += std::chrono::duration<double>(Clock::now() - generated).count();
      }
      bar.Finish();
      FinishRow(draws, pooled, meter, &row);
      report.rows.push_back(std::move(row));
    }
  }

  std::fputs(FormatMotionEvalTable(report).c_str(), stdout);
  if (!args.json.empty()) SMD_RETURN_IF_ERROR(WriteFileAtomically(args.json, MotionEvalJson(report).dump(2) + "\n"));
  if (!args.html.empty()) SMD_RETURN_IF_ERROR(WriteFileAtomically(args.html, MotionEvalHtml(report)));
  return absl::OkStatus();
}

}  // namespace

void AddEvalMotionCommand(CLI::App& eval, int* exit_code) {
  auto args = std::make_shared<EvalMotionArgs>();
  CLI::App* cmd = eval.add_subcommand(
      "motion", "FID, R-precision, diversity, action accuracy, physical metrics and smoothness, with a Real row");
  cmd->add_option("--model", args->models,
                  "model bundle (repeatable: scored in one table; default models/smd-default.smdmodel)");
  cmd->add_option("--evaluator", args->evaluator, "motion evaluator (.smdeval)")->capture_default_str();
  cmd->add_option("--sampler", args->samplers, "SAMPLER-STEPS to score, e.g. ddim-50 (repeatable; default the model's)");
  cmd->add_option("--grid-dynamic", args->grid_dynamic, "s_d values of a guidance grid at the first sampler")
      ->delimiter(',');
  cmd->add_option("--grid-shape", args->grid_shape, "s_s values of that grid")->delimiter(',');
  cmd->add_option("--motions", args->motions, "test clips to generate for (at least 32)")->capture_default_str();
  cmd->add_option("--repeats", args->repeats, "draws, for the 95 % intervals")->capture_default_str();
  cmd->add_option("--frames", args->frames, "frames per motion (20 fps)")->capture_default_str();
  cmd->add_option("--subjects", args->subjects, "procedural subjects the splits are drawn from")->capture_default_str();
  cmd->add_option("--mm-texts", args->mm_texts, "texts for MultiModality (0: none)")->capture_default_str();
  cmd->add_option("--mm-generations", args->mm_generations, "motions per MultiModality text")->capture_default_str();
  cmd->add_option("--batch", args->batch, "motions generated together")->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed")->capture_default_str();
  cmd->add_option("--prompts", args->prompts,
                  "score these prompts instead of the test captions: one per line, TEXT or ACTION<TAB>TEXT (the "
                  "action the classifier should see: the \"text acc.\" column)");
  cmd->add_option("--json", args->json, "also write the report as JSON");
  cmd->add_option("--html", args->html, "also write an HTML report with plots");
  AddCaptureOptions(cmd, &args->capture);
  cmd->add_option("--device", args->device, "cpu, cuda or cuda:N")->capture_default_str();
  cmd->add_flag("--no-progress", args->no_progress, "no progress bars");
  cmd->callback([args, exit_code] { ReportStatus(Run(*args), exit_code); });
}

}  // namespace smd::tools
