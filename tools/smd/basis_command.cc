// `smd basis MESH`: compute (or load from the cache) a mesh's spectral basis and print
// its reconstruction-error table.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/geometry/mesh_io.h"
#include "core/geometry/topology.h"
#include "core/geometry/vertex_groups.h"
#include "core/spectral/basis_cache.h"
#include "core/spectral/basis_file.h"
#include "core/spectral/reconstruction_error.h"
#include "core/util/status_macros.h"
#include "spdlog/spdlog.h"
#include "tools/smd/commands.h"

namespace smd::tools {
namespace {

struct BasisArgs {
  std::string mesh;
  int k = 0;
  std::string group;
  std::string groups_file;
  std::string units = "m";
  std::string method = "auto";
  std::string cache_dir;
  bool no_cache = false;
  std::string out;
  std::string error_ply;
};

// The paper's Figure 3 ks, plus the exact k = N for meshes small enough to decompose.
constexpr int kTableKs[] = {128, 256, 512, 1024, 2048};
constexpr int kExactMaxVertices = 3000;

// Blue (0) -> green -> red (1): a readable error map in any viewer.
void ErrorColour(float t, uint8_t* rgb) {
  t = std::clamp(t, 0.0f, 1.0f);
  const float r = std::clamp(2.0f * t - 0.5f, 0.0f, 1.0f);
  const float g = 1.0f - std::abs(2.0f * t - 1.0f);
  const float b = std::clamp(1.5f - 2.0f * t, 0.0f, 1.0f);
  rgb[0] = static_cast<uint8_t>(255 * r);
  rgb[1] = static_cast<uint8_t>(255 * g);
  rgb[2] = static_cast<uint8_t>(255 * b);
}

absl::Status RunBasis(const BasisArgs& args) {
  const std::map<std::string, double> mm_per_unit = {{"m", 1000}, {"dm", 100}, {"cm", 10}, {"mm", 1}};
  const double to_mm = mm_per_unit.at(args.units);

  if (!args.group.empty() && args.groups_file.empty()) {
    return absl::InvalidArgumentError("--group needs --groups FILE (the vertex-group JSON)");
  }
  SMD_ASSIGN_OR_RETURN(Mesh mesh, args.group.empty()
                                      ? ReadMesh(args.mesh)
                                      : ReadMeshGroup(args.mesh, args.groups_file, args.group));
  const int n = mesh.num_vertices();
  std::printf("mesh: %s%s\n", args.mesh.c_str(),
              args.group.empty() ? "" : absl::StrFormat(" (group '%s')", args.group).c_str());
  std::printf("topology: %s\n", AnalyzeTopology(mesh).ToString().c_str());
  std::printf("topology hash: %016llx\n",
              static_cast<unsigned long long>(TopologyHash(mesh.faces, n)));

  std::vector<int> ks;
  for (int k : kTableKs) {
    if (k < n && (args.k == 0 || k <= args.k)) ks.push_back(k);
  }
  if (n <= kExactMaxVertices && (args.k == 0 || args.k == n)) ks.push_back(n);
  if (args.k > 0 && std::find(ks.begin(), ks.end(), args.k) == ks.end()) ks.push_back(args.k);
  std::sort(ks.begin(), ks.end());
  if (ks.empty()) ks.push_back(n);
  const int k = ks.back();
  if (k > n) {
    return absl::InvalidArgumentError(absl::StrFormat("--k %d exceeds the vertex count %d", k, n));
  }

  EigenSolverOptions options;
  options.k = k;
  options.method = args.method == "sparse"  ? EigenMethod::kSparse
                   : args.method == "dense" ? EigenMethod::kDense
                                            : EigenMethod::kAuto;
  const auto start = std::chrono::steady_clock::now();
  bool from_cache = false;
  SpectralBasis basis;
  if (args.no_cache) {
    SMD_ASSIGN_OR_RETURN(basis, ComputeSpectralBasis(mesh, options));
  } else {
    const BasisCache cache(args.cache_dir + "/basis");
    SMD_ASSIGN_OR_RETURN(basis, cache.GetOrCompute(mesh, options, &from_cache));
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("basis: k = %d of N = %d, %s in %.2f s\n", k, n,
              from_cache ? "loaded from cache" : "computed", seconds);
  std::printf("eigenvalues: %.6g .. %.6g\n", basis.eigenvalues(0), basis.eigenvalues(k - 1));
  if (!args.out.empty()) {
    SMD_RETURN_IF_ERROR(SaveSpectralBasis(basis, args.out));
    std::printf("wrote %s\n", args.out.c_str());
  }

  SMD_ASSIGN_OR_RETURN(std::vector<ReconstructionStats> table,
                       ReconstructionTable(basis, mesh.vertices, ks));
  std::printf("\nreconstruction error per vertex (mm)\n");
  std::printf("%8s %12s %12s %12s\n", "k", "mean", "p95", "max");
  for (const ReconstructionStats& row : table) {
    std::printf("%8d %12.4f %12.4f %12.4f%s\n", row.k, row.mean * to_mm, row.p95 * to_mm,
                row.max * to_mm, row.k == n ? "   (k = N)" : "");
  }

  if (!args.error_ply.empty()) {
    SMD_ASSIGN_OR_RETURN(Eigen::VectorXf errors, PerVertexReconstructionError(basis, mesh.vertices, k));
    const float scale = std::max(errors.maxCoeff(), 1e-12f);
    VertexColors colours(n, 3);
    for (int v = 0; v < n; ++v) ErrorColour(errors(v) / scale, &colours(v, 0));
    SMD_RETURN_IF_ERROR(WritePly(args.error_ply, mesh, {.binary = true, .colors = &colours}));
    std::printf("\nwrote %s: error at k = %d as vertex colour, blue 0 mm .. red %.3f mm\n",
                args.error_ply.c_str(), k, scale * to_mm);
  }
  return absl::OkStatus();
}

}  // namespace

void AddBasisCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<BasisArgs>();
  CLI::App* cmd = app.add_subcommand(
      "basis", "Compute or load a mesh's spectral basis and print its reconstruction error");
  cmd->add_option("mesh", args->mesh, "mesh file (.obj or .ply)")->required();
  cmd->add_option("--k", args->k,
                  "eigenvectors to compute (default: the largest of 128..2048 below N, "
                  "or N for meshes up to 3000 vertices)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--group", args->group, "use only this vertex group (needs --groups)");
  cmd->add_option("--groups", args->groups_file, "vertex-group JSON (MakeHuman format)");
  cmd->add_option("--units", args->units, "mesh units, for the mm table: m|dm|cm|mm")
      ->check(CLI::IsMember({"m", "dm", "cm", "mm"}));
  cmd->add_option("--method", args->method, "eigensolver: auto|sparse|dense")
      ->check(CLI::IsMember({"auto", "sparse", "dense"}));
  args->cache_dir = DefaultCacheDirectory();
  cmd->add_option("--cache", args->cache_dir, "cache directory")->capture_default_str();
  cmd->add_flag("--no-cache", args->no_cache, "always compute; do not read or write the cache");
  cmd->add_option("--out", args->out, "also write the basis to this .smdbasis file");
  cmd->add_option("--error-ply", args->error_ply,
                  "write the mesh with per-vertex error at the largest k as colours");
  cmd->callback([args, exit_code] {
    const absl::Status status = RunBasis(*args);
    if (!status.ok()) {
      spdlog::error("{}", status.ToString());
      *exit_code = 1;
    }
  });
}

}  // namespace smd::tools
