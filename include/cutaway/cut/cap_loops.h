#pragma once
/// The cap steps of a plane cut (cut/plane_cut.h), after the plane passes (cut/plane_split.h):
/// collect the edges that bound the cap on a plane, chain them into closed loops, triangulate
/// the loops. Section division reads a region's cross-section loops and painting its cap
/// polygons through sectionLoops().

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "cutaway/cut/plane_cut.h"
#include "cutaway/cut/plane_split.h"
#include "cutaway/geometry/mesh.h"
#include "cutaway/geometry/triangulate.h"

namespace cutaway::cut {

/// A directed edge between two vertex ids.
using Edge = std::array<std::uint32_t, 2>;

/// Closed loops of vertices lying in one plane: loop k is ids[o_k .. o_k + sizes[k]) with
/// o_k = sizes[0] + ... + sizes[k - 1]; points[j] are the plane coordinates (PlaneFrame::to2d)
/// of ids[j]. Outer boundaries run counter-clockwise in the frame, holes clockwise.
struct PlaneLoops {
  std::vector<std::uint32_t> ids;
  std::vector<std::uint32_t> sizes;
  std::vector<Vec2> points;
  std::size_t holes = 0;  ///< loops that run clockwise

  std::size_t loopCount() const { return sizes.size(); }
  void clear() {
    ids.clear();
    sizes.clear();
    points.clear();
    holes = 0;
  }
};

/// Scratch of the cap steps, kept by the caller so that repeated cuts allocate nothing.
struct CapScratch {
  VertexBuckets buckets;
  std::vector<std::uint32_t> group, first;
  std::vector<int> net;
  std::vector<char> used;
  std::vector<Edge> planeEdges;
};

/// Appends to `out` the edges where the kept surface ends on plane `index`: edges of
/// `triangles` with both ends on the plane (bit `index` of onPlane) that no edge running the
/// other way cancels, reversed, so that the cap runs opposite to the surface and closes it.
/// Throws Error(InvalidArgument) "not manifold along plane index + 1" when an edge is left over
/// twice in one direction.
void collectCapEdges(const std::vector<Tri>& triangles, std::size_t vertexCount, const std::vector<std::uint8_t>& onPlane, std::size_t index,
                     std::vector<Edge>& out, CapScratch& scratch);

/// Chains `edges` into closed loops (a vertex where the section pinches may start several
/// edges), drops loops of fewer than 3 vertices, and writes the loops with their plane
/// coordinates in `frame` into `out` (cleared first). Throws Error(InvalidArgument) naming
/// plane `index` + 1 when a loop does not close.
void chainLoops(std::span<const Edge> edges, const std::vector<Vec3>& positions, const PlaneFrame& frame, std::size_t index, PlaneLoops& out,
                CapScratch& scratch);

/// Triangulates the loops by the even-odd rule (constrained Delaunay, no new points) into
/// triangles of vertex ids, appended to `out`. Throws Error(InvalidArgument) naming plane
/// `index` + 1 when the loops cross or overlap.
void triangulateCap(const PlaneLoops& loops, std::size_t index, geometry::LoopTriangulator& triangulator, std::vector<Tri>& scratch,
                    std::vector<Tri>& out);

/// The cross-section of a closed mesh by a plane: the loops bounding the cap that a cut by
/// `plane` would get, in the plane's frame (planeFrame(plane)). Ids index `sectionMesh`, the
/// cut mesh's vertices, when given. Throws as PlaneCutter does for a mesh that is not closed.
PlaneLoops sectionLoops(const geometry::Mesh& closedMesh, const Plane& plane, std::vector<Vec3>* sectionMesh = nullptr);

}  // namespace cutaway::cut
