#include "cutaway/volume/dense_field.h"

#include <algorithm>

#include "cutaway/memory.h"
#include "cutaway/parallel.h"

namespace cutaway::volume {

double DenseField::sample(const Vec3& world) const {
  const Vec3 v = transform.toVoxel(world);
  double r = 0;
  int i0[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    const double c = std::clamp(v[a], 0.0, double(dims[a] - 1));
    i0[a] = std::min(int(c), std::max(dims[a] - 2, 0));
    t[a] = dims[a] > 1 ? c - i0[a] : 0.0;
  }
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
    const double w = (dx ? t[0] : 1 - t[0]) * (dy ? t[1] : 1 - t[1]) * (dz ? t[2] : 1 - t[2]);
    if (w == 0) continue;
    r += w * at(std::min(i0[0] + dx, dims.x() - 1), std::min(i0[1] + dy, dims.y() - 1), std::min(i0[2] + dz, dims.z() - 1));
  }
  return r;
}

Vec3 DenseField::gradient(const Vec3& world) const {
  const double h = transform.voxelSize;
  Vec3 g;
  for (int a = 0; a < 3; ++a) {
    Vec3 e = Vec3::Zero();
    e[a] = h;
    g[a] = (sample(world + e) - sample(world - e)) / (2 * h);
  }
  return g;
}

DenseField toDense(const ScalarGrid& grid) {
  DenseField f;
  f.dims = grid.dims();
  f.transform = grid.transform();
  resizePrefaulted(f.values, std::size_t(f.dims.prod()));
  // Row by row, a brick's 8 voxels of a row at a time (a uniform brick's as a fill): one slot
  // lookup per 8 voxels instead of per voxel.
  constexpr int n = ScalarGrid::kBrickSize;
  const int nx = f.dims.x();
  parallelFor(std::size_t(f.dims.z()), [&](std::size_t kk) {
    const int k = int(kk);
    for (int j = 0; j < f.dims.y(); ++j) {
      float* row = f.values.data() + f.index(0, j, k);
      for (int bi = 0; bi < grid.brickDims().x(); ++bi) {
        const std::size_t b = grid.brickIndex(bi, j / n, k / n);
        const int i0 = bi * n, w = std::min(n, nx - i0);
        if (grid.brickUniform(b)) {
          std::fill(row + i0, row + i0 + w, grid.brickValue(b));
          continue;
        }
        const float* src = grid.brickData(b)->data() + ScalarGrid::voxelOffset(0, j, k);
        std::copy(src, src + w, row + i0);  // x is fastest inside a brick too
      }
    }
  });
  return f;
}

ScalarGrid fromDense(const DenseField& field, float clamp) {
  ScalarGrid grid(field.dims, clamp, field.transform);
  constexpr int n = ScalarGrid::kBrickSize;
  parallelFor(grid.brickCount(), [&](std::size_t b) {
    const Index3 base = grid.brickCoord(b) * n;
    ScalarGrid::Brick values;
    bool same = true;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const Index3 v = (base + Index3(i, j, k)).cwiseMin(field.dims - Index3::Ones());  // past the border: repeat it
          const float x = std::clamp(field.at(v.x(), v.y(), v.z()), -clamp, clamp);
          const int o = ScalarGrid::voxelOffset(i, j, k);
          values[std::size_t(o)] = x;
          same = same && x == values[0];
        }
    // Distinct bricks: each task writes only its own slot.
    if (same) grid.setBrickUniform(b, values[0]);
    else std::copy(values.begin(), values.end(), grid.writableBrick(b).begin());
  }, 8);
  return grid;
}

}  // namespace cutaway::volume
