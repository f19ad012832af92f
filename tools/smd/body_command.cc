// `smd body build | info | sample`: write the procedural body to a .smdbody file (cached),
// describe a body, and write a shaped, posed body as a mesh.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "core/body/body_forward.h"
#include "core/body/body_model.h"
#include "core/body/body_model_file.h"
#include "core/body/poses.h"
#include "core/body/procedural_body.h"
#include "core/geometry/mesh_io.h"
#include "core/util/status_macros.h"
#include "spdlog/spdlog.h"
#include "tools/smd/commands.h"

namespace smd::tools {
namespace {

struct BodyArgs {
  std::string cache_dir;
  std::string body;   // --body FILE (info, sample); empty: the procedural body
  std::string out;    // build: .smdbody; sample: .obj/.ply
  bool force = false;
  std::string shape;  // name=value,...
  bool random_shape = false;
  uint32_t seed = 0;
  std::string pose = "tpose";
};

std::string DefaultBodyPath(const std::string& cache_dir) {
  return cache_dir + "/body/procedural.smdbody";
}

// The procedural body, and its copy at `path` for other tools. Building takes about a
// second, so the body is always built: a copy written by an older version of the generator
// carries the same id but other vertices or faces, and using it would silently mismatch
// models and bases made since. The copy is rewritten when it differs (or with `force`).
absl::StatusOr<BodyModel> GetProceduralBody(const std::string& path, bool force,
                                            bool* from_cache) {
  *from_cache = false;
  SMD_ASSIGN_OR_RETURN(BodyModel body, BuildProceduralBody());
  if (!force && std::filesystem::exists(path)) {
    absl::StatusOr<BodyModel> cached = LoadBodyModel(path);
    if (cached.ok() && BodyModelHash(*cached) == BodyModelHash(body)) {
      *from_cache = true;
      return body;
    }
    spdlog::warn("{}: {}; rewriting", path,
                 cached.ok() ? absl::StrFormat("written by another version of the generator (hash %016x)",
                                               BodyModelHash(*cached))
                             : cached.status().ToString());
  }
  SMD_RETURN_IF_ERROR(SaveBodyModel(body, path));
  return body;
}

// --body FILE, or the procedural body from the cache.
absl::StatusOr<BodyModel> LoadBodyArg(const BodyArgs& args, std::string* source) {
  if (!args.body.empty()) {
    *source = args.body;
    return LoadBodyModel(args.body);
  }
  *source = DefaultBodyPath(args.cache_dir);
  bool from_cache = false;
  return GetProceduralBody(*source, /*force=*/false, &from_cache);
}

// Height of the shaped template (metres): max y - min y, +Y up.
float Stature(const BodyModel& body, const Eigen::VectorXf& beta) {
  const Eigen::VectorXf offsets = body.shapedirs.leftCols(beta.size()) * beta;
  float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
  for (int v = 0; v < body.num_vertices(); ++v) {
    const float y = body.v_template(v, 1) + offsets(3 * v + 1);
    lo = std::min(lo, y);
    hi = std::max(hi, y);
  }
  return hi - lo;
}

std::string ValidNames(const BodyModel& body) {
  std::vector<std::string> names;
  for (const ShapeComponent& c : body.shape_components) names.push_back(c.name);
  return names.empty() ? "(none: the body has no shape components)" : absl::StrJoin(names, ", ");
}

// Parses "name=value,name=value" into `beta`, by component name.
absl::Status ApplyShapeArg(const BodyModel& body, const std::string& spec, Eigen::VectorXf* beta) {
  for (absl::string_view item : absl::StrSplit(spec, ',', absl::SkipWhitespace())) {
    const std::vector<absl::string_view> parts = absl::StrSplit(item, absl::MaxSplits('=', 1));
    float value = 0.0f;
    if (parts.size() != 2 || !absl::SimpleAtof(absl::StripAsciiWhitespace(parts[1]), &value)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("--shape: '%s' is not name=value (e.g. stature=1.5)", item));
    }
    const absl::string_view name = absl::StripAsciiWhitespace(parts[0]);
    int index = -1;
    for (int s = 0; s < body.num_shape_components(); ++s) {
      if (body.shape_components[s].name == name) index = s;
    }
    if (index < 0) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "--shape: unknown shape component '%s'; valid names: %s", name, ValidNames(body)));
    }
    const ShapeComponent& c = body.shape_components[index];
    if (value < c.min_value || value > c.max_value) {
      spdlog::warn("--shape {}={} is outside the component's range [{}, {}]", c.name, value,
                   c.min_value, c.max_value);
    }
    (*beta)(index) = value;
  }
  return absl::OkStatus();
}

absl::StatusOr<BodyPose> PoseArg(const BodyArgs& args, const BodyModel& body) {
  const int j = body.num_joints();
  if (args.pose == "tpose") return TPose(j);
  if (args.pose == "apose" || args.pose == "random") {
    if (j != kSmplNumJoints) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "--pose %s needs SMPL's %d-joint skeleton; this body has %d joints (use a pose file)",
          args.pose, kSmplNumJoints, j));
    }
    return args.pose == "apose" ? APose() : RandomPose(args.seed);
  }
  return ReadPoseFile(args.pose, j);
}

absl::Status RunBuild(const BodyArgs& args) {
  const std::string path = args.out.empty() ? DefaultBodyPath(args.cache_dir) : args.out;
  bool from_cache = false;
  SMD_ASSIGN_OR_RETURN(const BodyModel body, GetProceduralBody(path, args.force, &from_cache));
  std::printf("%s %s: %d vertices, %d faces, %d joints, %d shape components, hash %016llx\n",
              from_cache ? "reused" : "wrote", path.c_str(), body.num_vertices(),
              static_cast<int>(body.faces.rows()), body.num_joints(),
              body.num_shape_components(),
              static_cast<unsigned long long>(BodyModelHash(body)));
  return absl::OkStatus();
}

absl::Status RunInfo(const BodyArgs& args) {
  std::string source;
  SMD_ASSIGN_OR_RETURN(const BodyModel body, LoadBodyArg(args, &source));
  const int s = body.num_shape_components();
  std::printf("body: %s\n", source.c_str());
  std::printf("id: %s   hash: %016llx\n", body.id.c_str(),
              static_cast<unsigned long long>(BodyModelHash(body)));
  std::printf("vertices: %d   faces: %d   joints: %d   shape components: %d\n",
              body.num_vertices(), static_cast<int>(body.faces.rows()), body.num_joints(), s);
  std::printf("pose correctives: %s   vertex mirror: %s   joint mirror: %s\n",
              body.has_pose_correctives() ? "yes" : "no",
              body.vertex_mirror.empty() ? "no" : "yes", body.joint_mirror.empty() ? "no" : "yes");

  const Eigen::VectorXf zero = Eigen::VectorXf::Zero(s);
  const float mean_stature = Stature(body, zero);
  float lo = mean_stature, hi = mean_stature;
  std::printf("\n%-3s %-24s %15s %21s  %s\n", "#", "shape component", "range",
              "stature at min/max", "meaning");
  for (int i = 0; i < s; ++i) {
    const ShapeComponent& c = body.shape_components[i];
    Eigen::VectorXf beta = zero;
    beta(i) = c.min_value;
    const float at_min = Stature(body, beta);
    beta(i) = c.max_value;
    const float at_max = Stature(body, beta);
    lo = std::min({lo, at_min, at_max});
    hi = std::max({hi, at_min, at_max});
    std::printf("%-3d %-24s [%5.2f, %5.2f] %8.3f m %8.3f m  %s\n", i, c.name.c_str(),
                c.min_value, c.max_value, at_min, at_max, c.description.c_str());
  }
  std::printf("\nstature: %.3f m at zero shape; %.3f .. %.3f m over the components' ranges "
              "(one component at a time)\n",
              mean_stature, lo, hi);
  return absl::OkStatus();
}

absl::Status RunSample(const BodyArgs& args) {
  std::string source;
  SMD_ASSIGN_OR_RETURN(const BodyModel body, LoadBodyArg(args, &source));
  const int s = body.num_shape_components();
  Eigen::VectorXf beta =
      args.random_shape ? RandomShape(body, args.seed) : Eigen::VectorXf::Zero(s);
  if (!args.shape.empty()) SMD_RETURN_IF_ERROR(ApplyShapeArg(body, args.shape, &beta));
  SMD_ASSIGN_OR_RETURN(const BodyPose pose, PoseArg(args, body));
  SMD_ASSIGN_OR_RETURN(const BodyModelTensors tensors,
                       BodyModelTensors::Create(body, c10::Device(c10::kCPU)));
  SMD_ASSIGN_OR_RETURN(Vertices vertices, PoseVertices(tensors, beta, pose));
  const Mesh mesh{std::move(vertices), body.faces};
  SMD_RETURN_IF_ERROR(WriteMesh(args.out, mesh));

  std::vector<std::string> values;
  for (int i = 0; i < s; ++i) {
    values.push_back(absl::StrFormat("%s=%.3f", body.shape_components[i].name, beta(i)));
  }
  std::printf("body: %s\nshape: %s\npose: %s\nstature (shaped template): %.3f m\nwrote %s\n",
              source.c_str(), values.empty() ? "(none)" : absl::StrJoin(values, ",").c_str(),
              args.pose.c_str(), Stature(body, beta), args.out.c_str());
  return absl::OkStatus();
}

void SetCallback(CLI::App* cmd, const std::shared_ptr<BodyArgs>& args, int* exit_code,
                 absl::Status (*run)(const BodyArgs&)) {
  cmd->callback([args, exit_code, run] {
    const absl::Status status = run(*args);
    if (!status.ok()) {
      spdlog::error("{}", status.ToString());
      *exit_code = 1;
    }
  });
}

}  // namespace

void AddBodyCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<BodyArgs>();
  args->cache_dir = DefaultCacheDirectory();
  CLI::App* body = app.add_subcommand("body", "Build, describe and sample parametric bodies");
  body->require_subcommand(1);
  body->add_option("--cache", args->cache_dir, "cache directory (the procedural body lives in "
                                               "<cache>/body/procedural.smdbody)")
      ->capture_default_str();

  CLI::App* build = body->add_subcommand("build", "Write the procedural body (.smdbody), cached");
  build->add_option("--out", args->out, "output file (default: <cache>/body/procedural.smdbody)");
  build->add_flag("--force", args->force, "rebuild even if a valid file exists");
  SetCallback(build, args, exit_code, RunBuild);

  CLI::App* info = body->add_subcommand(
      "info", "Print a body's sizes, shape components and stature range");
  info->add_option("--body", args->body, ".smdbody file (default: the procedural body)");
  SetCallback(info, args, exit_code, RunInfo);

  CLI::App* sample = body->add_subcommand("sample", "Write a shaped, posed body as OBJ or PLY");
  sample->add_option("--body", args->body, ".smdbody file (default: the procedural body)");
  sample->add_option("--shape", args->shape,
                     "shape coefficients by component name, e.g. stature=1.5,mass=-0.5 "
                     "(others 0, or random with --random)");
  sample->add_flag("--random", args->random_shape,
                   "draw every coefficient uniformly within its component's range");
  sample->add_option("--seed", args->seed, "seed for --random and --pose random")
      ->capture_default_str();
  sample->add_option("--pose", args->pose, "tpose | apose | random | FILE.json")
      ->capture_default_str();
  sample->add_option("--out", args->out, "output mesh (.obj or .ply)")->required();
  SetCallback(sample, args, exit_code, RunSample);
}

}  // namespace smd::tools
