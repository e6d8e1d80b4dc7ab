#pragma once
/// Inflation of closed 2D contours into a rotund height field (owada2003 section 3.1, Teddy's
/// look by a better-behaved route): the region inside an odd number of contours (so nested
/// contours leave holes) gets the height sqrt(u), where u solves the Poisson problem
/// Laplace(u) = -4 inside with u = 0 on every contour. A circle of radius R becomes exactly a
/// hemisphere of radius R; thin parts stay thin, wide parts grow thick, with no chordal axis
/// to prune.

#include <vector>

#include "cutaway/geometry/stroke.h"
#include "cutaway/progress.h"

namespace cutaway::sketch {

struct InflateOptions {
  /// Solve-grid cell in pixels; 0 picks one so the longer side of the contours' box has about
  /// `maxCells` cells.
  double cellPx = 0.0;
  int maxCells = 160;       ///< in [16, 1024]
  double thickness = 1.0;   ///< scales the height; 1 keeps circles round, in (0, 10]
};

/// The inflated height over the screen, in pixels, zero outside the region.
class HeightField {
 public:
  HeightField() = default;
  HeightField(Vec2 origin, double cell, int nx, int ny, std::vector<double> heights, std::vector<double> distance)
      : mOrigin(origin), mCell(cell), mNx(nx), mNy(ny), mHeight(std::move(heights)), mDistance(std::move(distance)) {}
  /// Bilinear height at a screen point (pixels), 0 outside the grid.
  double at(const Vec2& px) const;
  /// Signed distance to the contours at a screen point (pixels, negative inside), exact near
  /// the contours and clamped to +-bandPx() farther away.
  double distance(const Vec2& px) const;
  double bandPx() const { return mBand; }
  double maxHeight() const;
  Vec2 origin() const { return mOrigin; }
  double cell() const { return mCell; }
  int nx() const { return mNx; }
  int ny() const { return mNy; }

 private:
  Vec2 mOrigin = Vec2::Zero();  // pixel position of sample (0, 0)
  double mCell = 1;
  int mNx = 0, mNy = 0;
  std::vector<double> mHeight;
  std::vector<double> mDistance;
  double mBand = 0;
  friend HeightField inflate(const std::vector<geometry::Stroke>&, const InflateOptions&, const ProgressFn&);
};

/// Inflates closed contours. Throws Error(InvalidStroke) naming the contour that is empty, too
/// short, has NaN points, self-intersects, or when contours cross each other or enclose no area.
HeightField inflate(const std::vector<geometry::Stroke>& contours, const InflateOptions& options = {},
                    const ProgressFn& progress = {});

}  // namespace cutaway::sketch
