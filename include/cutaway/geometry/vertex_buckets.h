#pragma once
/// Linear-time grouping of items by a vertex id: a counting sort (bucketByVertex) and the
/// numbering of distinct undirected edges built on it (groupEdges). The plane cut's edge
/// tables and cap netting and the topology checks use them instead of sorting (O(n log n)
/// and, at a million triangles, most of the time of a check).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace cutaway::geometry {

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

}  // namespace cutaway::geometry
