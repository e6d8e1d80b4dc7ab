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

namespace cutaway::cut {

/// Undirected edge id of each triangle corner k (edge tri[k] -> tri[k + 1]) at 3 t + k.
struct EdgeTable {
  std::vector<std::uint32_t> cornerEdge;
  std::size_t edgeCount = 0;
};

/// Items sorted by a vertex: those of vertex v are order[start[v] .. start[v + 1]).
struct VertexBuckets {
  std::vector<std::uint32_t> start, order, cursor;
};

/// Counting sort of `count` items by key(item), a vertex id below `vertices`, into `g`.
template <class Key>
void bucketByVertex(std::size_t count, std::size_t vertices, Key&& key, VertexBuckets& g) {
  g.start.assign(vertices + 1, 0);
  for (std::size_t e = 0; e < count; ++e) ++g.start[key(e) + 1];
  for (std::size_t v = 0; v < vertices; ++v) g.start[v + 1] += g.start[v];
  g.order.resize(count);
  g.cursor.assign(g.start.begin(), g.start.end() - 1);  // a moving slot per vertex
  for (std::size_t e = 0; e < count; ++e) g.order[g.cursor[key(e)]++] = std::uint32_t(e);
}

/// Numbers the distinct undirected edges among `count` items (item e joins vertices lo(e) <=
/// hi(e)) in linear time: a counting sort by the lower vertex, then equal upper vertices matched
/// inside each small bucket. group[e] gets its edge's number, numbered in order of the lower
/// vertex, then of first appearance. Returns the number of distinct edges.
template <class Lo, class Hi>
std::size_t groupEdges(std::size_t count, std::size_t vertices, Lo&& lo, Hi&& hi, VertexBuckets& g, std::vector<std::uint32_t>& group) {
  bucketByVertex(count, vertices, lo, g);
  group.resize(count);
  std::size_t groups = 0;
  for (std::size_t v = 0; v < vertices; ++v) {
    const std::uint32_t b = g.start[v], e = g.start[v + 1];
    for (std::uint32_t x = b; x < e; ++x) {
      const auto h = hi(g.order[x]);
      std::uint32_t y = b;
      while (y < x && hi(g.order[y]) != h) ++y;
      group[g.order[x]] = y < x ? group[g.order[y]] : std::uint32_t(groups++);
    }
  }
  return groups;
}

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
