#pragma once
/// Triangulation of planar polygons with holes: constrained Delaunay, decided by CGAL's exact
/// predicates. No Steiner points are added: every output vertex is an input vertex.

#include <cstdint>
#include <memory>
#include <span>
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
/// finite, or two loop edges cross (loops must be simple and disjoint; they may touch at a
/// vertex). Vertices repeated exactly are merged; triangles then use the first occurrence.
Triangulation2 triangulateLoops(const std::vector<std::vector<Vec2>>& loops);

/// Triangulates an outer loop with holes; same rules as triangulateLoops().
Triangulation2 triangulatePolygon(const PolygonWithHoles& polygon);

/// The same triangulation with its working memory kept between calls: once it has seen an
/// input of a given size it allocates nothing, so a cap re-triangulated on every frame of a
/// plane drag costs no heap traffic. Not thread-safe; one per thread.
class LoopTriangulator {
 public:
  LoopTriangulator();
  ~LoopTriangulator();
  LoopTriangulator(LoopTriangulator&&) noexcept;
  LoopTriangulator& operator=(LoopTriangulator&&) noexcept;

  /// `points` holds the loops one after another; `loopSizes` the number of points of each
  /// loop (each at least 3). Replaces the contents of `triangles` by the counter-clockwise
  /// triangles, as indices into `points`, of the region inside an odd number of loops. Same
  /// rules and errors as triangulateLoops(); on a throw `triangles` is left empty.
  void triangulate(std::span<const Vec2> points, std::span<const std::uint32_t> loopSizes, std::vector<Tri>& triangles);

 private:
  struct Impl;
  std::unique_ptr<Impl> mImpl;
};

}  // namespace cutaway::geometry
