// `smd data build|info|export-clip`: the spectral training dataset (core/data).
//
//   smd data build --source procedural --out out/data-procedural --subjects 120 --mirror
//   smd data build --source procedural --out out/data-mixed --subjects 120 --mirror
//       --bvh-dir ../shared/data/cmu-mocap/bvh --bvh-dir ../shared/data/cmu-mocap/bvh-mb
//       --descriptions ../shared/data/cmu-mocap/descriptions.tsv
//       --captions ../shared/data/cmu-mocap/captions.tsv
//       --mapping models/retarget/cmu_daz_to_smpl.json --mapping models/retarget/cmu_asf_to_smpl.json
//       --mapping models/retarget/cmu_mb_to_smpl.json --capture-weight 0.25    (one line)
//   smd data info out/data-procedural
//   smd data export-clip out/data-procedural --index 0 --out out/clip0/
#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "absl/strings/str_format.h"
#include "core/body/body_model_file.h"
#include "core/body/procedural_body.h"
#include "core/body/smpl_import.h"
#include "core/data/capture_mix.h"
#include "core/data/concatenated_source.h"
#include "core/data/dataset_builder.h"
#include "core/data/dataset_format.h"
#include "core/data/file_sources.h"
#include "core/data/procedural_source.h"
#include "core/data/sample_export.h"
#include "core/motion/motion_descriptions.h"
#include "core/motion/procedural_motion.h"
#include "core/util/status_macros.h"
#include "spdlog/spdlog.h"
#include "tools/smd/capture_sources.h"
#include "tools/smd/commands.h"
#include "tools/smd/dataset_body.h"

namespace smd::tools {
namespace {

struct DataArgs {
  // build
  std::string source = "procedural";
  std::string out;
  // --k, --fps, --window, --stride, --seed, --mirror, --threads bind straight to these.
  DatasetBuildOptions build;
  int clips = 0;
  int subjects = 100;
  std::string body;
  // --bvh-dir, --descriptions, --captions, --mapping: the one folder of --source bvh, or
  // the real capture mixed into --source procedural (core/data/capture_mix.h).
  CaptureArgs capture;
  double capture_weight = CaptureMixOptions{}.weight;
  std::string amass_dir, smpl_model;
  std::string cache_dir;
  bool no_progress = false;
  // info / export-clip
  std::string dataset;
  std::string sample_id;
  int64_t index = -1;
};

// The body a dataset is built on or was built with: --body, the SMPL model for AMASS, or
// smd's procedural body.
absl::StatusOr<BodyModel> LoadBody(const DataArgs& args) {
  if (!args.body.empty()) return LoadBodyModel(args.body);
  if (args.source == "amass") {
    if (args.smpl_model.empty()) {
      return absl::InvalidArgumentError("--source amass needs --smpl-model FILE.npz or --body");
    }
    return ImportSmplNpz(args.smpl_model, {});
  }
  return BuildProceduralBody();
}

absl::StatusOr<std::vector<JointMapping>> ReadMappings(const std::vector<std::string>& files) {
  std::vector<JointMapping> mappings;
  for (const std::string& file : files) {
    SMD_ASSIGN_OR_RETURN(JointMapping mapping, ReadJointMapping(file));
    mappings.push_back(std::move(mapping));
  }
  return mappings;
}

// The procedural library with the --bvh-dir folders' real capture mixed in at
// --capture-weight, posed on the library's own bodies; `parts` keeps both sources alive.
absl::StatusOr<std::unique_ptr<MotionSource>> MixedSource(
    const BodyModel& body, const DataArgs& args, std::unique_ptr<ProceduralMotionSource> procedural,
    std::vector<std::unique_ptr<MotionSource>>* parts, CaptureManifest* plan) {
  const CaptureArgs& capture = args.capture;
  if (capture.mappings.empty()) return absl::InvalidArgumentError("--bvh-dir needs --mapping FILE.json");
  SMD_ASSIGN_OR_RETURN(std::vector<JointMapping> mappings, ReadMappings(capture.mappings));
  std::map<std::string, std::string> human;
  if (!capture.captions.empty()) {
    SMD_ASSIGN_OR_RETURN(human, ReadDescriptionsTsv(capture.captions));
  }
  std::vector<CaptureFolder> folders;
  for (const std::string& dir : capture.bvh_dirs) {
    folders.push_back({dir, FolderDescriptions(dir, capture.descriptions)});
  }
  const DatasetBuildOptions& b = args.build;
  CaptureMixOptions o;
  o.weight = args.capture_weight;
  o.fps = b.fps;
  o.window = b.window;
  o.stride = b.stride;
  o.min_frames = static_cast<int>(std::ceil(b.min_seconds * b.fps));
  o.split_ratios = b.split_ratios;
  o.seed = b.seed;
  o.other_train_samples =
      procedural->SamplesInSplit(Split::kTrain, b.split_ratios, b.window, b.stride, o.min_frames);
  o.bodies = ProceduralCaptureBodies(*procedural);
  spdlog::info("reading the real capture of {} folders", folders.size());
  SMD_ASSIGN_OR_RETURN(std::unique_ptr<CaptureMixSource> mix,
                       CaptureMixSource::Create(body, folders, std::move(mappings), std::move(human), o));
  *plan = mix->Plan();
  auto mixed = std::make_unique<ConcatenatedMotionSource>(
      "procedural+capture", std::vector<const MotionSource*>{procedural.get(), mix.get()});
  parts->push_back(std::move(procedural));
  parts->push_back(std::move(mix));
  return mixed;
}

void PrintCapture(const CaptureManifest& c, bool mirrored) {
  std::printf("capture: %lld real clips, weight %g, %.3f of the training samples%s\n",
              static_cast<long long>(c.clips), c.weight, c.train_fraction,
              mirrored ? " (counts below before mirroring)" : "");
  for (const char* split : {"train", "val", "test"}) {
    const auto w = c.windows.find(split);
    const auto s = c.samples.find(split);
    const auto p = c.performers.find(split);
    std::string performers;
    if (p != c.performers.end()) {
      for (const std::string& id : p->second) performers += (performers.empty() ? "" : " ") + id;
    }
    std::printf("  %-5s %5lld windows, %5lld samples; performers: %s\n", split,
                static_cast<long long>(w != c.windows.end() ? w->second : 0),
                static_cast<long long>(s != c.samples.end() ? s->second : 0),
                performers.empty() ? "-" : performers.c_str());
  }
}

absl::Status RunBuild(const DataArgs& args) {
  if (args.out.empty()) return absl::InvalidArgumentError("--out DIR is required");
  const CaptureArgs& capture = args.capture;
  if (!capture.bvh_dirs.empty() && args.source == "amass") {
    return absl::InvalidArgumentError("--bvh-dir mixes real capture into --source procedural only");
  }
  SMD_ASSIGN_OR_RETURN(BodyModel body, LoadBody(args));
  SMD_ASSIGN_OR_RETURN(SpectralBasis basis, LoadCachedBasis(body, args.build.k, args.cache_dir));

  DatasetBuildOptions options = args.build;
  std::vector<std::unique_ptr<MotionSource>> parts;  // what a mixed `source` reads; outlives it
  std::unique_ptr<MotionSource> source;
  if (args.source == "procedural") {
    ProceduralSourceOptions o;
    o.num_subjects = args.subjects;
    // --clips N: the fewest clips per (subject, action) that reach N in total.
    const int per = args.subjects * kNumActions;
    o.clips_per_action = args.clips > 0 ? std::max(1, (args.clips + per - 1) / per) : 3;
    o.seed = args.build.seed;
    o.fps = args.build.fps;
    auto procedural = std::make_unique<ProceduralMotionSource>(body, o);
    if (capture.bvh_dirs.empty()) {
      source = std::move(procedural);
    } else {
      CaptureManifest plan;
      SMD_ASSIGN_OR_RETURN(source, MixedSource(body, args, std::move(procedural), &parts, &plan));
      options.capture = std::move(plan);
    }
  } else if (args.source == "bvh") {
    if (capture.bvh_dirs.size() != 1 || capture.mappings.empty()) {
      return absl::InvalidArgumentError(
          "--source bvh needs one --bvh-dir DIR and --mapping FILE.json (to mix several "
          "folders into procedural motion: --source procedural --bvh-dir ...)");
    }
    SMD_ASSIGN_OR_RETURN(std::vector<JointMapping> mappings, ReadMappings(capture.mappings));
    RetargetOptions o;
    o.fps = args.build.fps;
    o.drop_first_frame = true;  // the CMU conversions start with a T-pose frame
    const std::string& dir = capture.bvh_dirs[0];
    SMD_ASSIGN_OR_RETURN(source, BvhDirectorySource::Create(body, dir, std::move(mappings),
                                                            FolderDescriptions(dir, capture.descriptions), o));
  } else {
    if (args.amass_dir.empty()) return absl::InvalidArgumentError("--source amass needs --amass-dir");
    AmassOptions o;
    o.fps = args.build.fps;
    SMD_ASSIGN_OR_RETURN(source, AmassDirectorySource::Create(body, args.amass_dir, o));
  }
  spdlog::info("source {}: {} clips", source->name(), source->num_clips());

  options.out_dir = args.out;
  options.progress = !args.no_progress;
  // Parallelism comes from the clip workers; LibTorch's own pool would oversubscribe.
  if (options.num_threads > 1) at::set_num_threads(1);
  SMD_ASSIGN_OR_RETURN(DatasetBuildReport r, BuildDataset(body, basis, *source, options));
  std::printf("dataset: %s\n", args.out.c_str());
  std::printf("clips: %lld read, %lld used, %lld dropped (< 1 s)\n",
              static_cast<long long>(r.clips_read), static_cast<long long>(r.clips_used),
              static_cast<long long>(r.clips_dropped));
  std::printf("samples: %lld (%lld frames), subjects: %lld, size: %.1f MB\n",
              static_cast<long long>(r.samples), static_cast<long long>(r.frames),
              static_cast<long long>(r.subjects), r.bytes / 1e6);
  std::printf("time: %.1f s wall, %.1f clips/s; thread-seconds: source %.1f, pose %.1f, "
              "canonicalise+transform %.1f; write %.1f s\n",
              r.wall_seconds, r.clips_read / std::max(r.wall_seconds, 1e-9), r.source_seconds,
              r.pose_seconds, r.transform_seconds, r.write_seconds);
  if (options.capture.has_value()) {
    SMD_ASSIGN_OR_RETURN(Dataset data, OpenDataset(args.out));
    PrintCapture(*data.manifest().capture, options.mirror);
  }
  return absl::OkStatus();
}

absl::Status RunInfo(const DataArgs& args) {
  SMD_ASSIGN_OR_RETURN(Dataset data, OpenDataset(args.dataset));
  const DatasetManifest& m = data.manifest();
  std::printf("dataset: %s (format %d, source %s)\n", args.dataset.c_str(), m.format_version,
              m.source.c_str());
  std::printf("body: %s (hash %016llx), %d vertices; basis topology %016llx\n",
              m.body_model_id.c_str(), static_cast<unsigned long long>(m.body_model_hash),
              m.num_vertices, static_cast<unsigned long long>(m.basis_topology_hash));
  std::printf("k = %d, fps = %g, window = %d, stride = %d, mirrored: %s, seed %llu\n", m.k, m.fps,
              m.window, m.stride, m.mirrored ? "yes" : "no",
              static_cast<unsigned long long>(m.seed));
  std::printf("\n%-6s %9s %8s %9s %11s\n", "split", "subjects", "clips", "samples", "frames");
  for (const char* split : {"train", "val", "test"}) {
    const auto it = m.splits.find(split);
    if (it == m.splits.end()) continue;
    std::printf("%-6s %9lld %8lld %9lld %11lld\n", split,
                static_cast<long long>(it->second.subjects),
                static_cast<long long>(it->second.clips), static_cast<long long>(it->second.samples),
                static_cast<long long>(it->second.frames));
  }
  std::printf("\n%-20s %8s %8s %8s\n", "action", "train", "val", "test");
  for (const std::string& action : m.action_names) {
    std::printf("%-20s", action.c_str());
    for (const char* split : {"train", "val", "test"}) {
      const auto it = m.splits.find(split);
      int64_t n = 0;
      if (it != m.splits.end()) {
        const auto a = it->second.samples_per_action.find(action);
        if (a != it->second.samples_per_action.end()) n = a->second;
      }
      std::printf(" %8lld", static_cast<long long>(n));
    }
    std::printf("\n");
  }
  uint64_t bytes = m.stats_bytes + m.subjects_bytes;
  for (const ShardInfo& s : m.shards) bytes += s.bytes;
  if (m.capture.has_value()) {
    std::printf("\n");
    PrintCapture(*m.capture, m.mirrored);
  }
  std::printf("\nfiles: %zu shards, %.1f MB in all (subjects %.1f MB, stats %.1f kB)\n",
              m.shards.size(), bytes / 1e6, m.subjects_bytes / 1e6, m.stats_bytes / 1e3);
  return absl::OkStatus();
}

absl::Status RunExport(DataArgs args) {
  if (args.out.empty()) return absl::InvalidArgumentError("--out DIR is required");
  SMD_ASSIGN_OR_RETURN(Dataset data, OpenDataset(args.dataset));
  const DatasetManifest& m = data.manifest();
  SMD_ASSIGN_OR_RETURN(BodyModel body, LoadDatasetBody(m, args.body));
  SMD_ASSIGN_OR_RETURN(SpectralBasis basis, LoadCachedBasis(body, m.k, args.cache_dir));
  SampleRecord sample;
  if (!args.sample_id.empty()) {
    SMD_ASSIGN_OR_RETURN(sample, data.FindSample(args.sample_id));
  } else {
    SMD_ASSIGN_OR_RETURN(sample, data.SampleAt(std::max<int64_t>(args.index, 0)));
  }
  SMD_ASSIGN_OR_RETURN(int frames, WriteSampleObjSequence(sample, basis, body.faces, args.out));
  std::printf("sample %s (subject %s, action %s): %d frames -> %s/frame_*.obj\n",
              sample.sample_id.c_str(), sample.subject.c_str(),
              sample.action_id >= 0 && sample.action_id < static_cast<int>(m.action_names.size())
                  ? m.action_names[sample.action_id].c_str()
                  : "-",
              frames, args.out.c_str());
  for (const std::string& c : sample.captions) std::printf("  caption: %s\n", c.c_str());
  return absl::OkStatus();
}

void Report(const absl::Status& status, int* exit_code) {
  if (!status.ok()) {
    spdlog::error("{}", status.ToString());
    *exit_code = 1;
  }
}

}  // namespace

void AddDataCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<DataArgs>();
  args->cache_dir = DefaultCacheDirectory();
  CLI::App* data = app.add_subcommand("data", "Build and inspect the spectral training dataset");
  data->require_subcommand(1);

  CLI::App* build = data->add_subcommand("build", "Build a dataset from motion clips");
  build->add_option("--source", args->source, "procedural|bvh|amass")
      ->check(CLI::IsMember({"procedural", "bvh", "amass"}))
      ->capture_default_str();
  build->add_option("--out", args->out, "output directory")->required();
  build->add_option("--k", args->build.k, "spectral coefficients")->capture_default_str();
  build->add_option("--fps", args->build.fps, "frame rate clips are resampled to")->capture_default_str();
  build->add_option("--window", args->build.window, "frames per sample")->capture_default_str();
  build->add_option("--stride", args->build.stride, "frames between windows")->capture_default_str();
  build->add_option("--clips", args->clips,
                    "procedural: at least this many clips (default 3 per subject and action)");
  build->add_option("--subjects", args->subjects, "procedural: bodies")->capture_default_str();
  build->add_option("--seed", args->build.seed, "procedural: seed")->capture_default_str();
  build->add_flag("--mirror", args->build.mirror, "add mirrored subjects (<id>~m)");
  build->add_option("--threads", args->build.num_threads, "worker threads")->capture_default_str();
  build->add_option("--body", args->body, "body model (.smdbody); default: the procedural body");
  // --bvh-dir, --descriptions, --captions, --mapping as smd train-evaluator reads them.
  AddCaptureOptions(build, &args->capture);
  build->add_option("--capture-weight", args->capture_weight,
                    "procedural with --bvh-dir: the fraction of training samples (and so of "
                    "training draws) that are real capture windows, in [0, 1)")
      ->check(CLI::Range(0.0, 0.999999))
      ->capture_default_str();
  build->add_option("--amass-dir", args->amass_dir, "amass: directory of AMASS .npz files");
  build->add_option("--smpl-model", args->smpl_model, "amass: SMPL/SMPL-H model .npz");
  build->add_option("--cache", args->cache_dir, "basis cache directory")->capture_default_str();
  build->add_flag("--no-progress", args->no_progress, "no progress bar");
  build->callback([args, exit_code] { Report(RunBuild(*args), exit_code); });

  CLI::App* info = data->add_subcommand("info", "Summarise a dataset's manifest");
  info->add_option("dir", args->dataset, "dataset directory")->required();
  info->callback([args, exit_code] { Report(RunInfo(*args), exit_code); });

  CLI::App* exp = data->add_subcommand("export-clip", "Write one sample as an OBJ sequence");
  exp->add_option("dir", args->dataset, "dataset directory")->required();
  auto* by_id = exp->add_option("--sample", args->sample_id, "sample id");
  exp->add_option("--index", args->index, "sample index in shard order")->excludes(by_id);
  exp->add_option("--out", args->out, "output directory for frame_000.obj ...")->required();
  exp->add_option("--body", args->body, "body model (.smdbody); default: the procedural body");
  exp->add_option("--cache", args->cache_dir, "basis cache directory")->capture_default_str();
  exp->callback([args, exit_code] { Report(RunExport(*args), exit_code); });
}

}  // namespace smd::tools
