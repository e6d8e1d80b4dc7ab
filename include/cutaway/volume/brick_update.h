#pragma once
/// Brick-by-brick loops over bricked grids: rewriting one brick's voxels so that copy-on-write
/// sharing and uniform bricks survive, and visiting the bricks under a box of voxels.

#include <algorithm>
#include <array>

#include "cutaway/volume/grid.h"

namespace cutaway::volume {

/// Rewrites brick b of `grid` (b < brickCount()): every one of its Grid<T>::kBrickVoxels voxels,
/// those of a border brick past dims() included, gets value(world, old) -> T, where world is
/// the voxel's center in world units and old its value now. A brick in which no value changes
/// is left as it was (shared storage stays shared, a uniform brick stays uniform); one whose
/// new values are all equal becomes uniform and releases its storage; any other gets its own
/// storage with the new values. Returns how many voxels changed value (compared with !=, so a
/// NaN counts as changed). Throws only what `value` throws, leaving the brick unchanged then.
template <class T, class F>
std::size_t rewriteBrick(Grid<T>& grid, std::size_t b, F&& value);

/// Stores `next` (Grid<T>::voxelOffset order) as brick b of `grid` the way rewriteBrick does:
/// unchanged values leave the brick as it was, equal values make it uniform. Returns how many
/// voxels changed value.
template <class T>
std::size_t storeBrick(Grid<T>& grid, std::size_t b, const std::array<T, Grid<T>::kBrickVoxels>& next) {
  const auto* data = grid.brickData(b);
  const T uniform = grid.brickValue(b);
  std::size_t changed = 0;
  if (data) {
    for (std::size_t o = 0; o < next.size(); ++o) changed += next[o] != (*data)[o];
  } else {
    for (std::size_t o = 0; o < next.size(); ++o) changed += next[o] != uniform;
  }
  bool same = true;
  for (std::size_t o = 0; o < next.size(); ++o) same &= next[o] == next[0];
  if (changed == 0) return 0;
  if (same) grid.setBrickUniform(b, next[0]);
  else std::copy(next.begin(), next.end(), grid.writableBrick(b).begin());
  return changed;
}

/// rewriteBrick with value(voxel, old) -> T, voxel the voxel's integer coordinates (those of a
/// border brick's voxels past dims() included): for rewrites that read other grids by index.
template <class T, class F>
std::size_t rewriteBrickAt(Grid<T>& grid, std::size_t b, F&& value) {
  constexpr int n = Grid<T>::kBrickSize;
  const Index3 base = grid.brickCoord(b) * n;
  const auto* data = grid.brickData(b);
  const T uniform = grid.brickValue(b);
  std::array<T, Grid<T>::kBrickVoxels> next;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int o = Grid<T>::voxelOffset(i, j, k);
        next[std::size_t(o)] = value(Index3(base.x() + i, base.y() + j, base.z() + k), data ? (*data)[std::size_t(o)] : uniform);
      }
  return storeBrick(grid, b, next);
}

template <class T, class F>
std::size_t rewriteBrick(Grid<T>& grid, std::size_t b, F&& value) {
  const GridTransform t = grid.transform();
  return rewriteBrickAt(grid, b, [&](const Index3& voxel, T old) { return value(t.toWorld(voxel.cast<double>()), old); });
}

/// Whether pred(b) holds for every brick b holding a voxel of the box from `lo` to `hi` (voxel
/// coordinates, both corners included, clipped to the grid; a box that misses the grid visits
/// nothing and gives true). Visits x fastest, then y, then z, and stops at the first brick for
/// which pred is false. Throws only what `pred` throws.
template <class T, class Pred>
bool allBricksIn(const Grid<T>& grid, const Index3& lo, const Index3& hi, Pred&& pred) {
  constexpr int s = Grid<T>::kBrickLog2;
  const Index3 v0 = lo.cwiseMax(Index3::Zero()), v1 = hi.cwiseMin(grid.dims() - Index3::Ones());
  if ((v0.array() > v1.array()).any()) return true;
  for (int bz = v0.z() >> s; bz <= v1.z() >> s; ++bz)
    for (int by = v0.y() >> s; by <= v1.y() >> s; ++by)
      for (int bx = v0.x() >> s; bx <= v1.x() >> s; ++bx)
        if (!pred(grid.brickIndex(bx, by, bz))) return false;
  return true;
}

}  // namespace cutaway::volume
