#pragma once
/// Baking particles into a colored voxel grid: a region's solid texture (owada2008 section 4,
/// Figure 9), which every later cut samples for the region's caps.

#include <cstdint>
#include <vector>

#include "cutaway/geometry/mesh.h"
#include "cutaway/model/particles.h"
#include "cutaway/progress.h"
#include "cutaway/volume/color_grid.h"

namespace cutaway::paint {

struct BakeOptions {
  int resolution = 256;  ///< voxels along the longest axis of `modelBounds`, in [8, 512]
  /// A particle thinner than this many texture voxels is drawn this thick, so it still shows.
  double minWidthVoxels = 1.2;
  ProgressFn progress;
};

/// The solid texture of a region: a grid over `regionBounds` (on the lattice of `resolution`
/// voxels along `modelBounds`' longest axis) holding `background` everywhere, with each particle
/// drawn over it in order: a tube of its example's width along its sample points, opaque out
/// to (1 - softness) of the radius and fading to transparent at the edge, blended "over" with
/// its color's alpha. Throws Error(InvalidArgument) for an empty box or a resolution out of range.
volume::SolidTexture bakeSolidTexture(const model::ParticleSet& particles, const geometry::Box3& regionBounds,
                                      const geometry::Box3& modelBounds, const Color& background, const BakeOptions& options = {});

/// Coverage (0..1) of a particle drawn with radius `radius` and `softness` at distance `d` from
/// its axis: 1 within (1 - softness) * radius, falling linearly to 0 at the radius.
double brushCoverage(double d, double radius, double softness);

}  // namespace cutaway::paint
