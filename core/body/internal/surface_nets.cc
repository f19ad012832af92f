#include "core/body/internal/surface_nets.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

#include "absl/strings/str_cat.h"

namespace smd {
namespace body_internal {
namespace {

using Eigen::Vector3d;

struct Lattice {
  int nx, ny, nz;
  int64_t Sample(int i, int j, int k) const { return (int64_t{k} * ny + j) * nx + i; }
  int64_t Cell(int i, int j, int k) const {
    return (int64_t{k} * (ny - 1) + j) * (nx - 1) + i;
  }
  int MirrorCellX(int i) const { return nx - 2 - i; }
};

}  // namespace

absl::StatusOr<SurfaceNetsMesh> SymmetricSurfaceNets(
    const SymmetricGrid& grid, const std::function<double(const Vector3d&)>& field) {
  const Lattice L{static_cast<int>(grid.xs.size()), static_cast<int>(grid.ys.size()),
                  static_cast<int>(grid.zs.size())};
  if (L.nx < 4 || L.ny < 3 || L.nz < 3 || L.nx % 2 != 0) {
    return absl::InvalidArgumentError("surface nets: grid too small or odd in x");
  }
  for (int i = 0; i < L.nx; ++i) {
    if (grid.xs[i] != -grid.xs[L.nx - 1 - i]) {
      return absl::InvalidArgumentError(absl::StrCat("surface nets: xs not symmetric at ", i));
    }
  }
  const int half = L.nx / 2;  // samples [half, nx) have x > 0

  // Sample the field on the x > 0 half only and copy it: exact sign symmetry.
  std::vector<double> value(static_cast<size_t>(L.nx) * L.ny * L.nz);
  for (int k = 0; k < L.nz; ++k) {
    for (int j = 0; j < L.ny; ++j) {
      for (int i = half; i < L.nx; ++i) {
        const double f = field(Vector3d(grid.xs[i], grid.ys[j], grid.zs[k]));
        value[L.Sample(i, j, k)] = f;
        value[L.Sample(L.nx - 1 - i, j, k)] = f;
      }
    }
  }
  auto inside = [&](int i, int j, int k) { return value[L.Sample(i, j, k)] < 0; };
  for (int k = 0; k < L.nz; ++k) {
    for (int j = 0; j < L.ny; ++j) {
      for (int i = 0; i < L.nx; ++i) {
        const bool boundary = i == 0 || j == 0 || k == 0 || i == L.nx - 1 ||
                              j == L.ny - 1 || k == L.nz - 1;
        if (boundary && inside(i, j, k)) {
          return absl::FailedPreconditionError("surface nets: surface reaches the grid boundary");
        }
      }
    }
  }

  // One vertex per cell with mixed corner signs, numbered in cell order.
  const int64_t num_cells = int64_t{L.nx - 1} * (L.ny - 1) * (L.nz - 1);
  std::vector<int> cell_vertex(static_cast<size_t>(num_cells), -1);
  std::vector<std::array<int, 3>> vertex_cell;
  for (int k = 0; k + 1 < L.nz; ++k) {
    for (int j = 0; j + 1 < L.ny; ++j) {
      for (int i = 0; i + 1 < L.nx; ++i) {
        int count = 0;
        for (int c = 0; c < 8; ++c) count += inside(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2));
        if (count == 0 || count == 8) continue;
        cell_vertex[L.Cell(i, j, k)] = static_cast<int>(vertex_cell.size());
        vertex_cell.push_back({i, j, k});
      }
    }
  }
  SurfaceNetsMesh out;
  const int n = static_cast<int>(vertex_cell.size());
  out.positions.resize(n);
  out.mirror.resize(n);
  for (int v = 0; v < n; ++v) {
    const auto [i, j, k] = vertex_cell[v];
    out.mirror[v] = cell_vertex[L.Cell(L.MirrorCellX(i), j, k)];
  }
  // Canonical cells (x >= 0) get the mean of their edge crossings; the rest mirror them.
  for (int v = 0; v < n; ++v) {
    const auto [i, j, k] = vertex_cell[v];
    if (i < half - 1) continue;
    Vector3d sum = Vector3d::Zero();
    int crossings = 0;
    for (int c = 0; c < 8; ++c) {
      const int a[3] = {i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2)};
      for (int axis = 0; axis < 3; ++axis) {
        if ((c >> axis) & 1) continue;  // each of the 12 edges once, from its low corner
        int b[3] = {a[0], a[1], a[2]};
        ++b[axis];
        const double va = value[L.Sample(a[0], a[1], a[2])];
        const double vb = value[L.Sample(b[0], b[1], b[2])];
        if ((va < 0) == (vb < 0)) continue;
        const double t = va / (va - vb);
        const Vector3d pa(grid.xs[a[0]], grid.ys[a[1]], grid.zs[a[2]]);
        const Vector3d pb(grid.xs[b[0]], grid.ys[b[1]], grid.zs[b[2]]);
        sum += pa + t * (pb - pa);
        ++crossings;
      }
    }
    out.positions[v] = sum / crossings;
    if (i == half - 1) out.positions[v].x() = 0.0;  // the column on the mirror plane
  }
  for (int v = 0; v < n; ++v) {
    if (vertex_cell[v][0] < half - 1) {
      const Vector3d& m = out.positions[out.mirror[v]];
      out.positions[v] = Vector3d(-m.x(), m.y(), m.z());
    }
  }

  // A key that a cell and its mirror share, to break exact ties mirror-consistently.
  auto fold_key = [&](int v) {
    const auto [i, j, k] = vertex_cell[v];
    return L.Cell(std::min(i, L.MirrorCellX(i)), j, k);
  };
  std::vector<std::array<int32_t, 3>> tris;
  auto emit_quad = [&](std::array<int64_t, 4> cells, bool outward_positive) {
    std::array<int, 4> q;
    for (int c = 0; c < 4; ++c) q[c] = cell_vertex[cells[c]];
    if (!outward_positive) std::swap(q[1], q[3]);
    // Split along the shorter diagonal: better triangles, and mirror quads agree
    // because mirrored positions are exact reflections.
    const double d02 = (out.positions[q[0]] - out.positions[q[2]]).squaredNorm();
    const double d13 = (out.positions[q[1]] - out.positions[q[3]]).squaredNorm();
    bool split02 = d02 < d13;
    if (d02 == d13) {
      // By value: std::minmax of temporaries would return dangling references.
      const int64_t a0 = fold_key(q[0]), a2 = fold_key(q[2]);
      const int64_t b1 = fold_key(q[1]), b3 = fold_key(q[3]);
      const std::pair<int64_t, int64_t> k02(std::min(a0, a2), std::max(a0, a2));
      const std::pair<int64_t, int64_t> k13(std::min(b1, b3), std::max(b1, b3));
      split02 = k02 < k13;
    }
    if (split02) {
      tris.push_back({q[0], q[1], q[2]});
      tris.push_back({q[0], q[2], q[3]});
    } else {
      tris.push_back({q[1], q[2], q[3]});
      tris.push_back({q[1], q[3], q[0]});
    }
  };
  // Quads around each sign-changing edge, counter-clockwise about the edge's axis; the
  // normal points from the inside sample to the outside one.
  for (int k = 1; k + 1 < L.nz; ++k) {
    for (int j = 1; j + 1 < L.ny; ++j) {
      for (int i = 0; i + 1 < L.nx; ++i) {
        if (inside(i, j, k) == inside(i + 1, j, k)) continue;
        emit_quad({L.Cell(i, j - 1, k - 1), L.Cell(i, j, k - 1), L.Cell(i, j, k),
                   L.Cell(i, j - 1, k)},
                  inside(i, j, k));
      }
    }
  }
  for (int k = 1; k + 1 < L.nz; ++k) {
    for (int j = 0; j + 1 < L.ny; ++j) {
      for (int i = 1; i + 1 < L.nx; ++i) {
        if (inside(i, j, k) == inside(i, j + 1, k)) continue;
        emit_quad({L.Cell(i - 1, j, k - 1), L.Cell(i - 1, j, k), L.Cell(i, j, k),
                   L.Cell(i, j, k - 1)},
                  inside(i, j, k));
      }
    }
  }
  for (int k = 0; k + 1 < L.nz; ++k) {
    for (int j = 1; j + 1 < L.ny; ++j) {
      for (int i = 1; i + 1 < L.nx; ++i) {
        if (inside(i, j, k) == inside(i, j, k + 1)) continue;
        emit_quad({L.Cell(i - 1, j - 1, k), L.Cell(i, j - 1, k), L.Cell(i, j, k),
                   L.Cell(i - 1, j, k)},
                  inside(i, j, k));
      }
    }
  }
  out.faces.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t f = 0; f < tris.size(); ++f) {
    for (int c = 0; c < 3; ++c) out.faces(static_cast<Eigen::Index>(f), c) = tris[f][c];
  }
  return out;
}

}  // namespace body_internal
}  // namespace smd
