#pragma once
/// Bilinear sampling of a scalar field stored on a regular 2D grid of nodes.

#include <algorithm>
#include <cstddef>
#include <span>

#include "cutaway/geometry/types.h"

namespace cutaway::geometry {

/// The bilinear interpolation at point p of a field with nx * ny node values, row after row
/// (x fastest): values[j * nx + i] is the value at origin + cell * (i, j), in the caller's
/// units (cell > 0). Points outside the nodes' box [origin, origin + cell * (nx - 1, ny - 1)],
/// NaN points, and grids with fewer than 2 nodes along an axis give `outside`. At a node it is
/// that node's value, on the box's far edges it interpolates the last row or column.
/// `values` must hold at least nx * ny entries (not checked); throws nothing.
inline double sampleBilinear(std::span<const double> values, int nx, int ny, const Vec2& origin, double cell, const Vec2& p,
                             double outside) {
  if (nx < 2 || ny < 2) return outside;
  const double fx = (p.x() - origin.x()) / cell, fy = (p.y() - origin.y()) / cell;
  if (!(fx >= 0 && fy >= 0 && fx <= nx - 1 && fy <= ny - 1)) return outside;
  const int i = std::min(int(fx), nx - 2), j = std::min(int(fy), ny - 2);
  const double tx = fx - i, ty = fy - j;
  auto v = [&](int a, int b) { return values[std::size_t(b) * std::size_t(nx) + std::size_t(a)]; };
  return (1 - ty) * ((1 - tx) * v(i, j) + tx * v(i + 1, j)) + ty * ((1 - tx) * v(i, j + 1) + tx * v(i + 1, j + 1));
}

}  // namespace cutaway::geometry
