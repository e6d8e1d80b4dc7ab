#pragma once
/// Triangulation of planar polygons with holes, on CGAL's constrained Delaunay triangulation
/// with exact predicates. No Steiner points are added: every output vertex is an input vertex.

#include <vector>

#include "cutaway/geometry/types.h"

namespace cutaway::geometry {

/// A simple outer loop with simple hole loops inside it (any orientation).
struct PolygonWithHoles {
  std::vector<Vec2> outer;
  std::vector<std::vector<Vec2>> holes;
};

struct Triangulation2 {
  std::vector<Vec2> vertices;   ///< the input vertices, loop after loop, in input order
  std::vector<Tri> triangles;   ///< counter-clockwise in the (x, y) frame
  double area() const;
};

/// Triangulates the region inside an odd number of the given closed loops (even-odd rule),
/// so loops may nest to any depth: outer, hole, island in the hole, ...
/// Throws Error(InvalidArgument) when a loop has fewer than 3 points, a coordinate is not
/// finite, or two loop edges cross or overlap (loops must be simple and disjoint).
/// Vertices repeated exactly are merged; triangles then use the first occurrence.
Triangulation2 triangulateLoops(const std::vector<std::vector<Vec2>>& loops);

/// Triangulates an outer loop with holes; same rules as triangulateLoops().
Triangulation2 triangulatePolygon(const PolygonWithHoles& polygon);

}  // namespace cutaway::geometry
