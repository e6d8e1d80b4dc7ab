#pragma once
/// Extrusion, Loop Extrusion and Sweep (owada2003 sections 3.2 to 3.4 and 4): a contour drawn
/// on the surface, the automatic rotation that shows it edge-on, and the second stroke that
/// adds a protuberance, digs a dent or a hole, hollows the inside, or sweeps the contours along
/// a path.

#include <vector>

#include "cutaway/geometry/camera.h"
#include "cutaway/geometry/stroke.h"
#include "cutaway/volume/grid.h"

namespace cutaway::sketch {

/// A closed stroke projected onto the surface, with its best-fit plane.
struct SurfaceContour {
  std::vector<Vec3> points;  ///< on the surface, in stroke order
  Vec3 center;               ///< centroid
  Vec3 normal;               ///< best-fit plane normal, pointing out of the surface (toward the viewer)
  Vec3 major, minor;         ///< in-plane principal axes, unit length
  double majorHalf = 0, minorHalf = 0;  ///< half extents along them, world units
};

/// Projects a closed stroke onto the zero level of `grid` (ray marching the distance field).
/// Throws Error(InvalidStroke) when a stroke point misses the surface.
SurfaceContour projectOntoSurface(const volume::ScalarGrid& grid, const geometry::Stroke& stroke, const geometry::Camera& camera);

/// The automatic rotation after a contour (section 3.5): the contour seen edge-on, its surface
/// normal pointing up the screen, at the same distance as `camera`.
geometry::Camera cameraForExtrusion(const geometry::Camera& camera, const SurfaceContour& contour);

/// Screen positions, in `camera`, of the two ends of the edge-on contour.
std::pair<Vec2, Vec2> contourEnds(const geometry::Camera& camera, const SurfaceContour& contour);

/// Whether `second` is an extrusion silhouette (each end within `tolerancePx` of an end of the
/// projected contour) rather than a sweep path.
bool isExtrusionStroke(const geometry::Camera& camera, const SurfaceContour& contour, const geometry::Stroke& second,
                       double tolerancePx = 40.0);

/// Extrudes: a silhouette running above the edge-on contour (outside the object) adds a
/// protuberance; one running below it (into the object) digs a dent or, when it passes through,
/// a hole. Returns +1 for an addition, -1 for a subtraction.
int extrude(volume::ScalarGrid& grid, const SurfaceContour& contour, const geometry::Camera& silhouetteCamera,
            const geometry::Stroke& silhouette);

/// Loop Extrusion: subtracts the region the closed `loop` (drawn in `loopCamera` around the
/// edge-on contour) encloses, thickened like the contour, in both directions: a cavity.
void loopExtrude(volume::ScalarGrid& grid, const SurfaceContour& contour, const geometry::Camera& loopCamera,
                 const geometry::Stroke& loop);

/// The outermost of nested contours (the one with the largest extent); `contours` must not be empty.
const SurfaceContour& outermostContour(const std::vector<SurfaceContour>& contours);

/// Sweep of nested contours along an open path (section 4's two-pass CSG): subtracts the sweep
/// of the outermost contour, then adds the sweeps of the regions between contours, so a pair
/// of nested contours gives a tube. The path is drawn in `pathCamera` on the plane through the
/// contours' center.
void sweep(volume::ScalarGrid& grid, const std::vector<SurfaceContour>& contours, const geometry::Camera& pathCamera,
           const geometry::Stroke& path);

}  // namespace cutaway::sketch
