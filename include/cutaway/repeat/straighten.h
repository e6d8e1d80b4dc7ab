#pragma once
/// The straightening stroke of the copy-paste paper (section 3.2 "Deformation of the model",
/// section 3.3 "Deformation by a single stroke", Figures 2 and 7): the user draws one stroke
/// along the central axis of a bent source; the stroke is straightened and the whole source
/// follows.
///
/// Steps (src/repeat/straighten.cpp, each a small function):
/// 1. The direction: vertical (Axis::Y) when the stroke's end points differ more in y than in
///    x, else horizontal (Axis::X).
/// 2. Covered cells: the source's depth image (rasterizeDepth) through the camera; a square
///    cell of gridPixels (the paper's 40) of the viewport is covered when a pixel in it is.
/// 3. The coarse mesh: two triangles per covered cell, corners shared (cells joined by an edge
///    form one part).
/// 4. Snapped vertices: the mesh vertices within half a cell of the stroke (the closest point
///    not one of its ends), each at arc length s along the stroke and signed offset d across
///    it; their targets lie on a straight line along the axis through the stroke's centroid
///    (arc-length weighted), at the same s (so the distances between them along the stroke are
///    kept) and the same d across the line. A part of the mesh with fewer than 2 snapped
///    vertices is left out (its points follow the nearest triangle kept).
/// 5. 2D ARAP (deform/arap_2d.h), step 1 only by default (the paper finds it more intuitive):
///    triangles may rotate and scale uniformly.
/// 6. Every point is located in the rest mesh and carried by its triangle's barycentric
///    coordinates, in the camera's screen plane at the depth it had (deform/barycentric.h);
///    points off the mesh (outside the covered cells or the viewport) by the affine map of the
///    nearest triangle. A mesh keeps its triangles (normals recomputed); a point cloud's
///    normals go through the inverse transpose of their triangle's linear map.
///
/// A straight stroke along the axis leaves every point where it is (up to rounding); a straight
/// stroke at an angle turns the source about the stroke's middle so the stroke is upright.

#include <cstddef>
#include <vector>

#include "cutaway/deform/arap_2d.h"
#include "cutaway/geometry/camera.h"
#include "cutaway/geometry/mesh.h"
#include "cutaway/geometry/stroke.h"
#include "cutaway/repeat/repetition.h"

namespace cutaway::repeat {

struct StraightenOptions {
  double gridPixels = 40;  ///< side of the coarse grid's cells, in pixels (the paper's 40), in [4, 400]
  /// The longest side of the depth image, in [16, 8192]: the depth image is made at the
  /// camera's own width x height when neither passes this, else at that size scaled down
  /// (aspect kept, rounded) and its pixels mapped back to the camera's pixels. Only which
  /// cells are covered is read from it, so a coarser image costs little precision.
  int depthPixels = 512;
  bool scaleAdjustment = false;  ///< ARAP step 2 as well (the paper uses step 1 only)
};

struct StraightenResult {
  geometry::Mesh source;         ///< the straightened source (vertices moved, connectivity kept)
  Axis axis = Axis::Y;           ///< the direction the stroke was straightened to
  double strokeLength = 0;       ///< pixels, along the stroke
  int constrainedVertices = 0;   ///< mesh vertices snapped to the stroke
  std::size_t meshVertices = 0;  ///< of the coarse screen mesh
  /// The coarse screen mesh (pixels of the camera) at rest and deformed (for an overlay, Fig. 7).
  deform::Mesh2 screenMesh;
  std::vector<Vec2> deformedScreen;
  std::vector<int> constrained;  ///< the snapped vertices of screenMesh
  std::vector<Vec2> targets;     ///< where they went, one per constrained vertex
};

/// Straightens `source` (seen through `camera`) along `stroke` (pixels of that camera; an open
/// polyline along the source's central axis, drawn in either direction). Throws
/// Error(InvalidStroke) for an empty/degenerate stroke (fewer than 2 distinct points, NaN or
/// infinite coordinates, shorter than a grid cell), Error(InvalidArgument) when the stroke
/// misses the rendered object (fewer than 2 mesh vertices snapped to it in any part of the
/// covered mesh), the source is empty or has a non-finite coordinate or a point behind the
/// eye, the camera is invalid, or an option is out of range.
StraightenResult straighten(const geometry::Mesh& source, const geometry::Camera& camera, const geometry::Stroke& stroke,
                            const StraightenOptions& options = {});

}  // namespace cutaway::repeat
