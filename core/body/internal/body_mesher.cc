#include "core/body/internal/body_mesher.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/body/internal/surface_nets.h"
#include "core/body/internal/symmetric_mesh.h"
#include "core/geometry/topology.h"

namespace smd {
namespace body_internal {
namespace {

using Eigen::Vector3d;

// The hands are only 2.5-3.5 cm thick and the thumb 2.5 cm across, about one coarse
// cell, so the grid is twice as fine across the hands (in x) and through the arms'
// horizontal band (in y). The body fits in |x| < 0.98, -0.03 < y < 1.76, |z| < 0.25.
constexpr double kFineXLo = 0.64, kFineXHi = 0.93;
constexpr double kFineYLo = 1.345, kFineYHi = 1.455;

SymmetricGrid MakeGrid(double h, double y_offset, double z_offset) {
  SymmetricGrid g;
  std::vector<double> positive;
  for (double x = 0.5 * h; x < 0.98;) {
    positive.push_back(x);
    x += (x >= kFineXLo && x < kFineXHi) ? 0.5 * h : h;
  }
  for (auto it = positive.rbegin(); it != positive.rend(); ++it) g.xs.push_back(-*it);
  g.xs.insert(g.xs.end(), positive.begin(), positive.end());
  for (double y = -0.03 - y_offset * h; y < 1.76;) {
    g.ys.push_back(y);
    y += (y >= kFineYLo && y < kFineYHi) ? 0.5 * h : h;
  }
  for (double z = -0.17 - z_offset * h; z < 0.25; z += h) g.zs.push_back(z);
  return g;
}

// Newton steps onto the zero level set along the field's gradient; at most `max_step`
// metres per step so that a poor gradient cannot throw a vertex across a thin part.
Vector3d Project(const BodySdf& sdf, Vector3d p, double max_step, bool on_mirror_plane) {
  for (int it = 0; it < 5; ++it) {
    const double f = sdf.Evaluate(p);
    const Vector3d g = sdf.Gradient(p);
    const double g2 = g.squaredNorm();
    if (g2 < 1e-12) break;
    Vector3d step = -f * g / g2;
    const double len = step.norm();
    if (len > max_step) step *= max_step / len;
    p += step;
    if (on_mirror_plane) p.x() = 0.0;
    if (std::abs(f) < 1e-7) break;
  }
  return p;
}

void MirrorPositions(BodyMesh* m) {
  MirrorFromCanonical(
      m->mirror, m->canonical, &m->positions,
      [](const Vector3d& p) { return ReflectX(p); },
      [](const Vector3d& p) { return Vector3d(0.0, p.y(), p.z()); });
}

// Moves every vertex onto the surface, then relaxes the uneven spacing of surface nets
// a little (half a Laplacian step, re-projected) so that triangles are rounder.
void ProjectAndRelax(const BodySdf& sdf, BodyMesh* m) {
  const int n = static_cast<int>(m->positions.size());
  const double max_step = 0.5 * m->grid_spacing;
  for (int v = 0; v < n; ++v) {
    if (m->canonical[v]) {
      m->positions[v] = Project(sdf, m->positions[v], max_step, m->mirror[v] == v);
    }
  }
  MirrorPositions(m);
  const std::vector<std::vector<int>> ring = VertexNeighbors(m->faces, n);
  for (int iteration = 0; iteration < 3; ++iteration) {
    std::vector<Vector3d> next = m->positions;
    for (int v = 0; v < n; ++v) {
      if (!m->canonical[v] || ring[v].empty()) continue;
      Vector3d mean = Vector3d::Zero();
      for (int u : ring[v]) mean += m->positions[u];
      mean /= static_cast<double>(ring[v].size());
      next[v] = Project(sdf, m->positions[v] + 0.5 * (mean - m->positions[v]), max_step,
                        m->mirror[v] == v);
    }
    m->positions = std::move(next);
    MirrorPositions(m);
  }
}

// Empty if the mesh is one closed genus-0 manifold without pinched vertices.
std::string TopologyProblem(const BodyMesh& m) {
  Mesh mesh;
  mesh.vertices.resize(static_cast<Eigen::Index>(m.positions.size()), 3);
  for (size_t v = 0; v < m.positions.size(); ++v) {
    mesh.vertices.row(static_cast<Eigen::Index>(v)) = m.positions[v].cast<float>().transpose();
  }
  mesh.faces = m.faces;
  const TopologyReport r = AnalyzeTopology(mesh);
  if (r.components != 1 || !r.closed_manifold() || r.euler_characteristic != 2) {
    return r.ToString();
  }
  const int pinched = CountNonManifoldVertices(m.faces, r.vertices);
  if (pinched > 0) return absl::StrCat(pinched, " non-manifold vertices");
  return "";
}

absl::StatusOr<BodyMesh> MeshAtSpacing(const BodySdf& sdf, double h, double y_offset,
                                       double z_offset) {
  const SymmetricGrid grid = MakeGrid(h, y_offset, z_offset);
  auto net = SymmetricSurfaceNets(grid, [&sdf](const Vector3d& p) { return sdf.Evaluate(p); });
  if (!net.ok()) return net.status();
  BodyMesh m;
  m.positions = std::move(net->positions);
  m.faces = std::move(net->faces);
  m.mirror = std::move(net->mirror);
  m.grid_spacing = h;
  if (!KeepLargestComponent(&m.positions, &m.faces, &m.mirror)) {
    return absl::InternalError("procedural body: the largest component is not symmetric");
  }
  m.canonical.resize(m.positions.size());
  for (size_t v = 0; v < m.positions.size(); ++v) {
    m.canonical[v] = m.positions[v].x() > 0 || m.mirror[v] == static_cast<int>(v);
  }
  return m;
}

}  // namespace

absl::StatusOr<BodyMesh> MeshBody(const BodySdf& sdf, int target_vertices) {
  if (target_vertices < 1000 || target_vertices > 100000) {
    return absl::InvalidArgumentError(
        absl::StrCat("procedural body: target_vertices ", target_vertices, " out of range"));
  }
  // Surface nets gives about 1.5 vertices per h^2 of surface; start near the 2 cm that
  // suits 7,000 vertices and correct by the square root of the count's ratio.
  double h = 0.02 * std::sqrt(7000.0 / target_vertices);
  int variant = 0;
  std::string last_problem;
  for (int attempt = 0; attempt < 24; ++attempt) {
    // Grid phases in y and z from a fixed low-discrepancy sequence (the golden ratio):
    // a different phase moves the samples off whatever made a pinch.
    const double y_offset = std::fmod(variant * 0.6180339887, 1.0);
    const double z_offset = std::fmod(variant * 0.3819660113, 1.0);
    auto mesh = MeshAtSpacing(sdf, h, y_offset, z_offset);
    if (!mesh.ok()) return mesh.status();
    const int n = static_cast<int>(mesh->positions.size());
    const double ratio = static_cast<double>(n) / target_vertices;
    if (ratio < 0.96 || ratio > 1.04) {
      h *= std::sqrt(ratio);
      continue;
    }
    last_problem = TopologyProblem(*mesh);
    if (last_problem.empty()) {
      ProjectAndRelax(sdf, &*mesh);
      last_problem = TopologyProblem(*mesh);  // relaxing moves vertices, not edges
      if (last_problem.empty()) return std::move(*mesh);
    }
    ++variant;
  }
  return absl::InternalError(
      absl::StrCat("procedural body: no grid gave a clean mesh; last: ", last_problem));
}

}  // namespace body_internal
}  // namespace smd
