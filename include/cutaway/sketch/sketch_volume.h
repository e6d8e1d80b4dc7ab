#pragma once
/// The volume side of sketch modeling (owada2003 sections 3 and 4): inflated contours added to
/// a signed-distance grid, screen-region cuts, deactivation masks, and the smoothed surface.
/// Grids hold distances in world units, negative inside, clamped to a narrow band so bricks far
/// from the surface stay uniform.

#include <vector>

#include "cutaway/geometry/camera.h"
#include "cutaway/geometry/mesh.h"
#include "cutaway/model/model.h"
#include "cutaway/sketch/inflate.h"
#include "cutaway/volume/grid.h"
#include "cutaway/volume/surface_extraction.h"

namespace cutaway::sketch {

/// Half-width of the stored distance band, in voxels.
inline constexpr double kBandVoxels = 3.0;

/// The region a sketch operation creates and edits when its "region" parameter names none.
inline constexpr const char* kDefaultRegion = "body";

/// World length of one screen pixel at world point x (the drawing scale there).
double pixelSize(const geometry::Camera& camera, const Vec3& x);

/// A new, empty grid for a sketch whose first shape is `field` drawn through `camera` on the
/// plane through `anchor` facing the viewer: a cube around the shape, `resolution` voxels a
/// side (16..512), `domain` world units wide (0: twice the shape's size).
volume::ScalarGrid makeSketchGrid(const HeightField& field, const geometry::Camera& camera, const Vec3& anchor, int resolution,
                                  double domain = 0);

/// Adds (union) the inflated shape, symmetric about the drawing plane through `anchor`.
/// Returns the number of voxels that changed.
std::size_t addInflated(volume::ScalarGrid& grid, const HeightField& field, const geometry::Camera& camera, const Vec3& anchor);

/// Removes everything that projects onto the `side` of the stroke (+1 left), leaving a flat cut
/// face along the extended stroke: the points x where side * geometry::leftDistance(
/// geometry::extendToScreenEdges(stroke, camera).points(), camera.project(x)) > 0 (the test the
/// renderer hides a deactivated part's particles by). Returns the number of voxels that changed.
std::size_t cutScreenRegion(volume::ScalarGrid& grid, const geometry::Stroke& stroke, const geometry::Camera& camera, int side = 1);

/// The region's volume with its deactivated parts removed (a copy; bricks are shared).
volume::ScalarGrid activeVolume(const model::Region& region);

/// Limits an edit of the region's stored volume to its active part (owada2003 section 3.3: an
/// exposed face works as an outer one): where `edited` holds less material than `before`, it
/// is removed only outside the region's deactivated parts (the result is `before` minus the
/// removed part outside them, as a distance field); material added stays everywhere. Only
/// bricks whose storage differs are visited. A region with nothing deactivated leaves `edited`
/// as it is. Returns the number of voxels rewritten; throws Error(InvalidArgument) when the two
/// grids differ in layout.
std::size_t keepHiddenParts(const model::Region& region, const volume::ScalarGrid& before, volume::ScalarGrid& edited);

/// The smoothed surface of a grid: marching cubes (reusing and updating `cache` when given),
/// then `smoothIterations` Taubin steps.
geometry::Mesh sketchSurface(const volume::ScalarGrid& grid, int smoothIterations = 10, volume::SurfaceCache* cache = nullptr);

/// What an open stroke across the model means (owada2003 section 3.3): a Cut, or, when it ends
/// with a corner, a Deactivate of the side the corner turns to.
struct CutStrokeMeaning {
  bool deactivate = false;
  int side = 1;                ///< +1 left, -1 right (the corner's direction for a deactivate)
  geometry::Stroke line;       ///< the stroke without its corner tail
};
/// Classifies a stroke by its end corner; throws Error(InvalidStroke) for fewer than 2 points or NaN.
CutStrokeMeaning classifyCutStroke(const geometry::Stroke& stroke);

/// Automatic rotation after a cut or deactivation (owada2003 section 3.5): the camera turned so
/// that the cut face is parallel to the screen, looking at it from the removed side.
geometry::Camera cameraFacingCut(const geometry::Camera& camera, const geometry::Stroke& stroke, int side = 1);

}  // namespace cutaway::sketch
