#pragma once
/// A 2D triangle mesh of a region of the plane (a screen region: the silhouette of a model, or
/// a rectangle around it), to deform with ArapDeformer. The boundary loops are resampled to
/// the target edge length and triangulated by the repository's constrained Delaunay
/// triangulation (geometry/triangulate.h); interior points on a triangular lattice of that
/// spacing are then inserted (Lawson flips, the boundary kept), so that triangles away from the
/// boundary are nearly equilateral and those along it well shaped (measured: smallest angle
/// above 30 degrees in a rectangle, above 20 along curved outlines).

#include <vector>

#include "cutaway/deform/arap_2d.h"
#include "cutaway/geometry/triangulate.h"

namespace cutaway::deform {

struct TessellationOptions {
  /// Target edge length, in the loops' units (pixels for a screen region); > 0.
  double edgeLength = 40.0;
  /// true: each loop is resampled at even steps of about edgeLength along it, keeping its
  /// corners (a turn of more than 45 degrees measured over edgeLength), so an outline traced
  /// pixel by pixel gives no slivers; where the resampled loops would cross, the loops are
  /// used as given instead. false: every input vertex is kept and edges longer than
  /// edgeLength are split evenly (the region exactly as given; short input edges make small
  /// triangles).
  bool resampleBoundary = true;
  /// Lattice points nearer a boundary edge than this times edgeLength are dropped; in
  /// [0.25, 1]. Smaller gives smaller triangles along the boundary, larger flatter ones.
  double clearance = 0.5;
  /// The most vertices the mesh may have (the lattice and the resampled boundary together).
  std::size_t maxVertices = 2'000'000;
};

/// Tessellates the region inside an odd number of the loops (even-odd rule, as
/// geometry::triangulateLoops: an outer loop, holes, islands in holes). Every vertex belongs to
/// a triangle; triangles are counter-clockwise. Throws Error(InvalidArgument) when an option is
/// out of range or NaN, the mesh would pass maxVertices, or as geometry::triangulateLoops (a
/// loop of fewer than 3 distinct points, a coordinate not finite, loop edges crossing).
Mesh2 tessellateLoops(const std::vector<std::vector<Vec2>>& loops, const TessellationOptions& options = {});

/// An outer loop with holes; as tessellateLoops().
Mesh2 tessellatePolygon(const geometry::PolygonWithHoles& polygon, const TessellationOptions& options = {});

/// The rectangle [lo, hi] (the screen around a model); as tessellateLoops(). Throws
/// Error(InvalidArgument) when hi is not above lo on both axes.
Mesh2 tessellateRectangle(const Vec2& lo, const Vec2& hi, const TessellationOptions& options = {});

}  // namespace cutaway::deform
