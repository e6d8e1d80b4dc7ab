#pragma once
/// Dense scalar fields: every voxel stored, x fastest. What the distance transforms and the
/// section module's per-voxel passes work on; bricked grids (grid.h) convert to and from them.

#include <vector>

#include "cutaway/volume/grid.h"

namespace cutaway::volume {

/// A dense scalar field: dims.x() * dims.y() * dims.z() values, x fastest, then y, then z;
/// voxel (i, j, k) has its center at transform.toWorld(i, j, k).
struct DenseField {
  Index3 dims = Index3::Zero();
  GridTransform transform;
  std::vector<float> values;

  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(dims.x()) * (std::size_t(j) + std::size_t(dims.y()) * std::size_t(k));
  }
  float at(int i, int j, int k) const { return values[index(i, j, k)]; }
  /// Trilinear interpolation at a world position, clamped to the border voxels.
  double sample(const Vec3& world) const;
  /// Central-difference gradient (world units) at a world position, clamped at the border.
  Vec3 gradient(const Vec3& world) const;
};

/// The values of a bricked grid, densified (parallel over z slices).
DenseField toDense(const ScalarGrid& grid);

/// A bricked grid holding `field`'s values with values clamped to [-clamp, clamp] (clamp > 0),
/// so that bricks far inside or outside become uniform; its background (outside the grid) is
/// +clamp. Parallel over bricks.
ScalarGrid fromDense(const DenseField& field, float clamp);

}  // namespace cutaway::volume
