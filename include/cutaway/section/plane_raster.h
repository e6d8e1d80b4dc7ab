#pragma once
/// 2D rasters on a section plane: signed distances to a stroke, sampled per voxel by the
/// division fields (one raster instead of a distance to every stroke segment per voxel).

#include <vector>

#include "cutaway/geometry/plane.h"
#include "cutaway/geometry/planar.h"
#include "cutaway/volume/dense_field.h"

namespace cutaway::section {

/// Values at the cell centers lo + (i, j) * cell, i < nx, j < ny, row-major (i fastest).
struct PlaneRaster {
  Vec2 lo = Vec2::Zero();
  double cell = 1;
  int nx = 0, ny = 0;
  std::vector<float> values;
  /// Bilinear value at p; `outside` beyond the raster.
  double sample(const Vec2& p, double outside) const;
};

/// Signed distance to the polyline `points` over the box [lo, hi] at `cell` spacing: for a
/// closed polyline negative inside (even-odd); for an open one extended straight past the box
/// at both ends, negative on its left (counter-clockwise side, in the plane's u, v). Parallel
/// over rows.
PlaneRaster signedDistanceRaster(const std::vector<Vec2>& points, bool closed, const Vec2& lo, const Vec2& hi, double cell);

/// The box of plane coordinates that the grid's box projects to.
geometry::Box2 planeFootprint(const volume::DenseField& field, const geometry::PlaneFrame& frame);

}  // namespace cutaway::section
