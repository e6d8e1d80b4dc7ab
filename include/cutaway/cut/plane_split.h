#pragma once
/// The first step of a plane cut (cut/plane_cut.h): one pass of one plane over a mesh. Every
/// triangle is split where the plane crosses it and both sides are kept, so that neighbours
/// share their split points and the next plane can split the result again; the last pass drops
/// what lies inside the removed region. Points are created once per mesh edge (found through an
/// edge table, no hashing), so a closed input stays closed.

#include <cstdint>
#include <vector>

#include "cutaway/cut/plane_cut.h"
#include "cutaway/geometry/mesh.h"
#include "cutaway/geometry/vertex_buckets.h"

namespace cutaway::cut {

/// Undirected edge id of each triangle corner k (edge tri[k] -> tri[k + 1]) at 3 t + k.
struct EdgeTable {
  std::vector<std::uint32_t> cornerEdge;
  std::size_t edgeCount = 0;
};

// Counting sorts by vertex, shared with geometry's topology checks (geometry/vertex_buckets.h).
using geometry::VertexBuckets;
using geometry::bucketByVertex;
using geometry::groupEdges;

/// The undirected edge ids of every triangle corner of `m` (linear time).
EdgeTable buildEdgeTable(const geometry::Mesh& m);

/// A mesh between plane passes: positions, triangles and their groups (Mesh::groups, per
/// CutGroup), with bit i of onPlane[v] set when vertex v lies exactly on plane i and bit i of
/// side[t] when triangle t lies on the removed side of plane i.
struct SplitMesh {
  geometry::Mesh mesh;
  std::vector<std::uint8_t> onPlane;  ///< per vertex
  std::vector<std::uint8_t> side;     ///< per triangle
};

/// Scratch of splitByPlane, kept between calls so repeated cuts allocate nothing.
struct SplitScratch {
  std::vector<double> s;
  std::vector<std::uint32_t> vertexOut, edgeOut;
  std::vector<std::uint8_t> onPlane;
};

/// One pass of plane `index` (unit normal `n`, offset `d`; vertices within `eps` of it count
/// as on it) over `in`, whose edge ids are `edges`, written into `out`. Not `last`: every vertex
/// is kept and `nextEdges` receives the edge table of `out` (an edge e kept whole has id 2e,
/// its halves 2e and 2e + 1, new edges inside one input triangle 2 edgeCount and up). `last`:
/// the triangles inside the removed region (side bits == `allSides`) are dropped and only the
/// vertices used are kept; `nextEdges` is left alone. Adds the new points to
/// stats.intersectionPoints. `in` and `out` must be different objects.
void splitByPlane(const SplitMesh& in, const EdgeTable& edges, const Vec3& n, double d, double eps, std::size_t index, bool last,
                  std::uint8_t allSides, SplitMesh& out, EdgeTable& nextEdges, CapStats& stats, SplitScratch& scratch);

}  // namespace cutaway::cut
