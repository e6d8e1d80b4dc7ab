#include "cutaway/cut/plane_cut.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/geometry/triangulate.h"

namespace cutaway::cut {

using geometry::Mesh;

namespace {

constexpr std::uint32_t kNone = UINT32_MAX;
// Marks a polygon corner that is already an output index (a split point), not an input vertex.
constexpr std::uint32_t kPointBit = 0x80000000u;

// Undirected edge id of each triangle corner k (edge tri[k] -> tri[k+1]), so that intersection
// points are keyed by mesh edge without hashing during a cut: built once per input mesh, and
// derived by each plane pass for the next.
struct EdgeTable {
  std::vector<std::uint32_t> cornerEdge;
  std::size_t edgeCount = 0;
};

// Items sorted by a vertex: those of vertex v are order[start[v] .. start[v + 1]).
struct VertexBuckets {
  std::vector<std::uint32_t> start, order, cursor;
};

// Counting sort of `count` items by key(item), a vertex id below `vertices`.
template <class Key>
void bucketByVertex(std::size_t count, std::size_t vertices, Key&& key, VertexBuckets& g) {
  g.start.assign(vertices + 1, 0);
  for (std::size_t e = 0; e < count; ++e) ++g.start[key(e) + 1];
  for (std::size_t v = 0; v < vertices; ++v) g.start[v + 1] += g.start[v];
  g.order.resize(count);
  g.cursor.assign(g.start.begin(), g.start.end() - 1);  // a moving slot per vertex
  for (std::size_t e = 0; e < count; ++e) g.order[g.cursor[key(e)]++] = std::uint32_t(e);
}

// Numbers the distinct undirected edges among `count` items (item e joins vertices lo(e) <
// hi(e)) in linear time: a counting sort by the lower vertex, then equal upper vertices matched
// inside each small bucket. group[e] gets its edge's number, numbered in order of the lower
// vertex, then of first appearance. Returns the number of distinct edges.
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

// Undirected edge ids of every triangle corner of the input; later passes derive theirs.
EdgeTable buildEdgeTable(const Mesh& m) {
  const auto& tris = m.triangles;
  auto end = [&](std::size_t c, int k) { return tris[c / 3][(c + std::size_t(k)) % 3]; };
  EdgeTable et;
  VertexBuckets scratch;
  et.edgeCount = groupEdges(
      3 * tris.size(), m.positions.size(), [&](std::size_t c) { return std::min(end(c, 0), end(c, 1)); },
      [&](std::size_t c) { return std::max(end(c, 0), end(c, 1)); }, scratch, et.cornerEdge);
  return et;
}

struct LineEntry {
  double t;
  std::uint32_t id;
};

// Everything a cut needs besides its input and output, kept from cut to cut so that a plane
// dragged over the same model allocates nothing once these have grown to its size.
struct Workspace {
  VertexBuckets buckets;
  std::vector<std::uint32_t> group, first;
  std::vector<int> net;
  std::vector<double> s;
  std::vector<std::uint32_t> vertexOut, edgeOut;
  std::vector<std::array<std::uint32_t, 2>> planeEdges;
  std::array<std::vector<std::array<std::uint32_t, 2>>, 3> capEdges;
  std::vector<char> used;
  Mesh cur, next;
  std::vector<std::uint8_t> onPlane, nextOn, side, nextSide;
  EdgeTable built;                      // the edge table of a later pass's mesh
  std::vector<std::uint32_t> nextEdges;  // the next one, while a pass builds it
  std::vector<LineEntry> line;
  std::vector<std::uint32_t> loopIds, loopSizes;
  std::vector<Vec2> loopPoints;
  std::vector<Tri> capTriangles;
  geometry::LoopTriangulator triangulator;
};

// Empties a mesh for reuse as an output, keeping its buffers.
void clearKeepingCapacity(Mesh& m) {
  m.positions.clear();
  m.triangles.clear();
  m.normals.clear();
  m.colors.clear();
  m.uvs.clear();
  m.groups.clear();
  m.groupNames.clear();
}

}  // namespace

PlaneFrame planeFrame(const Plane& plane) {
  const double len = plane.normal.norm();
  if (!plane.normal.allFinite() || !std::isfinite(plane.offset) || !(len > 0))
    throw Error(ErrorCode::InvalidArgument, "cut plane must have a finite, non-zero normal and a finite offset");
  PlaneFrame f;
  f.n = plane.normal / len;
  f.origin = -plane.offset / len * f.n;
  // u along the axis least aligned with n, for a well-conditioned frame.
  Vec3 axis = std::abs(f.n.x()) < 0.6 ? Vec3::UnitX() : (std::abs(f.n.y()) < 0.6 ? Vec3::UnitY() : Vec3::UnitZ());
  f.u = (axis - axis.dot(f.n) * f.n).normalized();
  f.v = f.n.cross(f.u);
  return f;
}

namespace {

struct PlaneData {
  Vec3 n;     // unit normal
  double d;   // offset for the unit normal
  PlaneFrame frame;
};

// Cuts closed mesh `in` by the removed region R = intersection of the planes' positive sides.
// Every triangle is split by every plane in turn (both sides kept, so neighbours always share
// their split points), the triangles inside R are dropped, and each plane gets a cap: the part
// of its section that borders R. Points are created once per edge and plane, caps reuse the
// surface's boundary vertices and the points where two planes' lines pierce the surface, so
// the result is watertight by construction.
// The result is left in ws.cur (valid until the next call).
const Mesh& cutByPlanes(const Mesh& in, const EdgeTable& firstEdges, std::span<const Plane> planes, CapStats& stats, Workspace& ws) {
  const std::size_t np = planes.size();
  std::array<PlaneData, 3> pd;
  for (std::size_t p = 0; p < np; ++p) {
    const double len = planes[p].normal.norm();
    pd[p] = {planes[p].normal / len, planes[p].offset / len, planeFrame(planes[p])};
  }
  const geometry::Box3 box = in.bounds();
  // Values this close to zero are on the plane; snapping per vertex keeps the topology consistent.
  const double eps = 1e-12 * std::max(1.0, (box.hi - box.lo).norm());
  const std::uint8_t allSides = std::uint8_t((1u << np) - 1);

  Mesh& cur = ws.cur;
  clearKeepingCapacity(cur);
  cur.positions.assign(in.positions.begin(), in.positions.end());
  cur.triangles.assign(in.triangles.begin(), in.triangles.end());
  if (in.groups.size() == in.triangles.size())
    cur.groups.assign(in.groups.begin(), in.groups.end());
  else
    cur.groups.assign(in.triangles.size(), kGroupOuter);
  std::vector<std::uint8_t>& onPlane = ws.onPlane;  // bit i: exactly on plane i
  std::vector<std::uint8_t>& side = ws.side;        // bit i: on the removed side of plane i
  onPlane.assign(cur.positions.size(), 0);
  side.assign(cur.triangles.size(), 0);
  const EdgeTable* et = &firstEdges;

  for (std::size_t p = 0; p < np; ++p) {
    const auto bit = std::uint8_t(1u << p);
    const bool last = p + 1 == np;
    if (p > 0) et = &ws.built;  // derived by the previous pass
    const std::size_t nv = cur.positions.size();
    ws.s.resize(nv);
    for (std::size_t v = 0; v < nv; ++v) {
      const double s = pd[p].n.dot(cur.positions[v]) + pd[p].d;
      if (std::abs(s) <= eps) onPlane[v] |= bit;
      ws.s[v] = (onPlane[v] & bit) ? 0.0 : s;
    }
    ws.edgeOut.assign(et->edgeCount, kNone);
    Mesh& next = ws.next;
    clearKeepingCapacity(next);
    // Earlier passes keep every vertex (later passes still split them); the last pass keeps
    // only the vertices its triangles use, which also compacts the result.
    std::vector<std::uint8_t>& nextOn = ws.nextOn;
    std::vector<std::uint8_t>& nextSide = ws.nextSide;
    nextOn.clear();
    nextSide.clear();
    if (!last) {
      next.positions.assign(cur.positions.begin(), cur.positions.end());
      nextOn.assign(onPlane.begin(), onPlane.end());
    } else {
      ws.vertexOut.assign(nv, kNone);
    }
    auto vertex = [&](std::uint32_t v) {
      if (!last) return v;
      if (ws.vertexOut[v] == kNone) {
        ws.vertexOut[v] = std::uint32_t(next.positions.size());
        next.positions.push_back(cur.positions[v]);
        nextOn.push_back(onPlane[v]);
      }
      return ws.vertexOut[v];
    };
    auto edgePoint = [&](std::uint32_t e, std::uint32_t a, std::uint32_t b) {
      if (ws.edgeOut[e] == kNone) {
        // Interpolate from the lower index so both triangles of the edge compute the same point.
        if (a > b) std::swap(a, b);
        const double sa = ws.s[a], sb = ws.s[b];
        const Vec3 q = cur.positions[a] + (cur.positions[b] - cur.positions[a]) * (sa / (sa - sb));
        ws.edgeOut[e] = std::uint32_t(next.positions.size());
        next.positions.push_back(q);
        // On every plane both edge ends are on, and on this one.
        nextOn.push_back(std::uint8_t((onPlane[a] & onPlane[b]) | bit));
        ++stats.intersectionPoints;
      }
      return ws.edgeOut[e];
    };
    // Before a later pass, the next mesh's edge table is derived here instead of rebuilt: an
    // edge e that stays whole keeps id 2e, its halves when split are 2e and 2e + 1 (by the
    // lower and the upper original endpoint), and edges inside one input triangle (the cut
    // segment, a quad's diagonal) get ids from 2 * edgeCount up.
    ws.nextEdges.clear();
    std::uint32_t localEdge = std::uint32_t(2 * et->edgeCount);
    auto emit = [&](const std::uint32_t* poly, const std::uint32_t* polyEdges, int n, std::uint32_t group, std::uint8_t mask) {
      if (last && mask == allSides) return;  // inside the removed region
      std::uint32_t v[4];
      for (int k = 0; k < n; ++k) v[k] = poly[k] & kPointBit ? poly[k] & ~kPointBit : vertex(poly[k]);
      const std::uint32_t diagonal = !last && n == 4 ? localEdge++ : kNone;
      for (int k = 1; k + 1 < n; ++k) {
        next.triangles.push_back({v[0], v[k], v[k + 1]});
        next.groups.push_back(group);
        nextSide.push_back(mask);
        if (!last)
          ws.nextEdges.insert(ws.nextEdges.end(), {k == 1 ? polyEdges[0] : diagonal, polyEdges[k], k + 2 == n ? polyEdges[n - 1] : diagonal});
      }
    };
    // Polygon corners' sources: input vertex tri[k] (k), or the point on input edge k (k + 4).
    std::uint8_t belowFrom[4], aboveFrom[4];
    std::uint32_t belowEdges[4], aboveEdges[4], wholeEdges[3];
    auto polygonEdges = [&](const std::uint8_t* from, int n, std::uint32_t t, const Tri& tri, std::uint32_t chord, std::uint32_t* out) {
      for (int c = 0; c < n; ++c) {
        const int x = from[c], y = from[(c + 1) % n];
        const std::uint32_t e = et->cornerEdge[3 * t + std::uint32_t(x & 3)];
        if (x < 4 && y < 4) {
          out[c] = 2 * e;  // consecutive input vertices: a whole input edge
        } else if (x < 4 && y == x + 4) {  // from tri[x] to the point on its edge
          out[c] = 2 * e + (tri[x] < tri[(x + 1) % 3] ? 0 : 1);
        } else if (x >= 4 && y == (x - 4 + 1) % 3) {  // from the point on edge k to tri[k + 1]
          out[c] = 2 * e + (tri[y] < tri[x - 4] ? 0 : 1);
        } else {
          out[c] = chord;
        }
      }
    };
    std::uint32_t below[4], above[4];
    for (std::uint32_t t = 0; t < cur.triangles.size(); ++t) {
      const Tri& tri = cur.triangles[t];
      const double s0 = ws.s[tri[0]], s1 = ws.s[tri[1]], s2 = ws.s[tri[2]];
      const std::uint32_t group = cur.groups[t];
      const std::uint8_t mask = side[t];
      if (!last)
        for (int k = 0; k < 3; ++k) wholeEdges[k] = 2 * et->cornerEdge[3 * t + std::uint32_t(k)];
      if (s0 >= 0 && s1 >= 0 && s2 >= 0 && !(s0 == 0 && s1 == 0 && s2 == 0)) {
        emit(tri.data(), wholeEdges, 3, group, std::uint8_t(mask | bit));
        continue;
      }
      if (s0 <= 0 && s1 <= 0 && s2 <= 0) {
        bool up = false;
        if (s0 == 0 && s1 == 0 && s2 == 0) {
          // A face lying in the plane bounds the material below it only if it faces up.
          const Vec3 fn = (cur.positions[tri[1]] - cur.positions[tri[0]]).cross(cur.positions[tri[2]] - cur.positions[tri[0]]);
          up = fn.dot(pd[p].n) <= 0;
        }
        emit(tri.data(), wholeEdges, 3, group, up ? std::uint8_t(mask | bit) : mask);
        continue;
      }
      int nb = 0, na = 0;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
        const double sa = ws.s[a], sb = ws.s[b];
        if (sa <= 0) belowFrom[nb] = std::uint8_t(k), below[nb++] = a;
        if (sa >= 0) aboveFrom[na] = std::uint8_t(k), above[na++] = a;
        if ((sa < 0 && sb > 0) || (sa > 0 && sb < 0)) {
          const std::uint32_t q = edgePoint(et->cornerEdge[3 * t + k], a, b) | kPointBit;
          belowFrom[nb] = aboveFrom[na] = std::uint8_t(k + 4);
          below[nb++] = q;
          above[na++] = q;
        }
      }
      if (!last) {  // the cut segment is the one edge both polygons share
        const std::uint32_t chord = localEdge++;
        polygonEdges(belowFrom, nb, t, tri, chord, belowEdges);
        polygonEdges(aboveFrom, na, t, tri, chord, aboveEdges);
      }
      if (nb >= 3) emit(below, belowEdges, nb, group, mask);
      if (na >= 3) emit(above, aboveEdges, na, group, std::uint8_t(mask | bit));
    }
    if (!last) {
      std::swap(ws.built.cornerEdge, ws.nextEdges);
      ws.built.edgeCount = localEdge;
    }
    std::swap(cur, next);
    std::swap(side, nextSide);
    std::swap(onPlane, nextOn);
  }

  // Cap edges per plane. (1) Where the kept surface ends on plane i: kept edges with both ends
  // on plane i that no kept twin cancels, reversed so the cap runs opposite to the surface.
  auto& capEdges = ws.capEdges;
  for (auto& c : capEdges) c.clear();
  for (std::size_t i = 0; i < np; ++i) {
    const auto bit = std::uint8_t(1u << i);
    ws.planeEdges.clear();
    for (const auto& tri : cur.triangles)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
        if ((onPlane[a] & bit) && (onPlane[b] & bit)) ws.planeEdges.push_back({a, b});
      }
    // Net the directions of equal edges: an edge and its twin cancel.
    const auto& pe = ws.planeEdges;
    const std::size_t distinct = groupEdges(
        pe.size(), cur.positions.size(), [&](std::size_t e) { return std::min(pe[e][0], pe[e][1]); },
        [&](std::size_t e) { return std::max(pe[e][0], pe[e][1]); }, ws.buckets, ws.group);
    ws.net.assign(distinct, 0);
    ws.first.assign(distinct, kNone);  // an edge of each group
    for (std::size_t e = 0; e < pe.size(); ++e) {
      ws.net[ws.group[e]] += pe[e][0] < pe[e][1] ? 1 : -1;
      if (ws.first[ws.group[e]] == kNone) ws.first[ws.group[e]] = std::uint32_t(e);
    }
    for (std::size_t g = 0; g < distinct; ++g) {
      const int net = ws.net[g];
      if (net > 1 || net < -1) throw Error(ErrorCode::InvalidArgument, "cut: the mesh is not manifold along plane " + std::to_string(i + 1));
      const auto& edge = pe[ws.first[g]];
      const std::uint32_t lo = std::min(edge[0], edge[1]), hi = std::max(edge[0], edge[1]);
      if (net != 0) capEdges[i].push_back(net > 0 ? std::array<std::uint32_t, 2>{hi, lo} : std::array<std::uint32_t, 2>{lo, hi});
    }
  }
  // (2) Where two caps meet: along the line of planes i and j, between the points where that
  // line pierces the surface (and the corner of three planes), inside the material and on the
  // removed region's face.
  if (np > 1) {
    std::uint32_t corner = kNone;
    if (np == 3) {
      Mat3 a;
      a << pd[0].n.transpose(), pd[1].n.transpose(), pd[2].n.transpose();
      if (std::abs(a.determinant()) > 1e-9) {
        const Vec3 c = a.partialPivLu().solve(Vec3(-pd[0].d, -pd[1].d, -pd[2].d));
        // Inside the material when an odd number of surface points lie before it on a line.
        const Vec3 dir = pd[1].n.cross(pd[0].n).normalized();
        int count = 0;
        for (std::size_t v = 0; v < cur.positions.size(); ++v)
          if ((onPlane[v] & 3) == 3 && cur.positions[v].dot(dir) < c.dot(dir)) ++count;
        if (count % 2 == 1) {
          corner = std::uint32_t(cur.positions.size());
          cur.positions.push_back(c);
          onPlane.push_back(7);
        }
      }
    }
    auto& line = ws.line;
    for (std::size_t i = 0; i < np; ++i)
      for (std::size_t j = 0; j < np; ++j) {
        if (i == j) continue;
        const Vec3 d = pd[j].n.cross(pd[i].n);
        if (d.norm() < 1e-9) continue;  // parallel planes meet nowhere
        const std::uint8_t both = std::uint8_t((1u << i) | (1u << j));
        line.clear();
        for (std::size_t v = 0; v < cur.positions.size(); ++v)
          if ((onPlane[v] & both) == both) line.push_back({cur.positions[v].dot(d), std::uint32_t(v)});
        std::sort(line.begin(), line.end(), [](const LineEntry& x, const LineEntry& y) { return x.t < y.t; });
        int parity = 0;
        for (std::size_t e = 0; e + 1 < line.size(); ++e) {
          if (line[e].id != corner) parity ^= 1;
          if (!parity) continue;
          const Vec3 mid = 0.5 * (cur.positions[line[e].id] + cur.positions[line[e + 1].id]);
          bool onFace = true;
          for (std::size_t k = 0; k < np; ++k)
            if (k != i && k != j && pd[k].n.dot(mid) + pd[k].d <= 0) onFace = false;
          if (onFace) capEdges[i].push_back({line[e].id, line[e + 1].id});
        }
      }
  }

  // Chain each plane's cap edges into loops and triangulate them.
  for (std::size_t i = 0; i < np; ++i) {
    auto& edges = capEdges[i];
    if (edges.empty()) continue;
    // Chain by start vertex: bucket the edges by it (linear), and take an unused edge from the
    // bucket of each loop's current end (pinch vertices have several).
    bucketByVertex(edges.size(), cur.positions.size(), [&](std::size_t e) { return edges[e][0]; }, ws.buckets);
    const auto& start = ws.buckets.start;
    const auto& order = ws.buckets.order;
    ws.used.assign(edges.size(), 0);
    auto findFrom = [&](std::uint32_t v) -> std::size_t {
      for (std::uint32_t k = start[v]; k < start[v + 1]; ++k)
        if (!ws.used[order[k]]) return order[k];
      return SIZE_MAX;
    };
    ws.loopIds.clear();
    ws.loopSizes.clear();
    ws.loopPoints.clear();
    for (std::size_t start = 0; start < edges.size(); ++start) {
      if (ws.used[start]) continue;
      const std::size_t begin = ws.loopIds.size();
      std::size_t e = start;
      const std::uint32_t first = edges[start][0];
      while (true) {
        ws.used[e] = 1;
        ws.loopIds.push_back(edges[e][0]);
        const std::uint32_t to = edges[e][1];
        if (to == first) break;
        e = findFrom(to);
        if (e == SIZE_MAX)
          throw Error(ErrorCode::InvalidArgument, "cut: the section outline on plane " + std::to_string(i + 1) + " does not close (is the mesh closed?)");
      }
      const std::size_t count = ws.loopIds.size() - begin;
      if (count < 3) {  // a sliver with no area
        ws.loopIds.resize(begin);
        continue;
      }
      double area = 0;
      for (std::size_t a = begin; a < ws.loopIds.size(); ++a) ws.loopPoints.push_back(pd[i].frame.to2d(cur.positions[ws.loopIds[a]]));
      for (std::size_t a = begin; a < ws.loopIds.size(); ++a) {
        const Vec2 &u = ws.loopPoints[a], &w = ws.loopPoints[a + 1 < ws.loopIds.size() ? a + 1 : begin];
        area += u.x() * w.y() - w.x() * u.y();
      }
      stats.holes += area < 0;
      ++stats.loops;
      ws.loopSizes.push_back(std::uint32_t(count));
    }
    if (ws.loopSizes.empty()) continue;
    try {
      ws.triangulator.triangulate(ws.loopPoints, ws.loopSizes, ws.capTriangles);
    } catch (const Error& e) {
      throw Error(ErrorCode::InvalidArgument, "cut: cannot triangulate the cap on plane " + std::to_string(i + 1) + ": " + e.what());
    }
    for (const auto& t : ws.capTriangles) {
      cur.triangles.push_back({ws.loopIds[t[0]], ws.loopIds[t[1]], ws.loopIds[t[2]]});
      cur.groups.push_back(kGroupCap + std::uint32_t(i));
    }
    stats.capTriangles += ws.capTriangles.size();
  }
  return cur;
}

// Copies a mesh into `out`, reusing out's buffers.
void copyInto(const Mesh& m, Mesh& out) {
  clearKeepingCapacity(out);
  out.positions.assign(m.positions.begin(), m.positions.end());
  out.triangles.assign(m.triangles.begin(), m.triangles.end());
  out.groups.assign(m.groups.begin(), m.groups.end());
}

}  // namespace

struct PlaneCutter::Impl {
  Mesh combined;  // outer + inners, inners oriented by nesting parity; groups per CutGroup
  EdgeTable combinedEdges;
  std::vector<Mesh> inners;  // outward oriented, for fillInner
  std::vector<EdgeTable> innerEdges;
  std::vector<std::uint32_t> innerOfTriangle;
  Workspace ws;
  std::vector<Mesh> innerBuffers;  // each inner solid's buffers between cuts
};

PlaneCutter::PlaneCutter(Mesh outer, std::vector<Mesh> inners) : mImpl(std::make_unique<Impl>()) {
  geometry::requireClosedManifold(outer, "outer mesh");
  for (std::size_t i = 0; i < inners.size(); ++i) geometry::requireClosedManifold(inners[i], "inner mesh " + std::to_string(i + 1));
  // Orient every input outward, then flip the inner ones that sit at odd nesting depth.
  auto outward = [](Mesh& m) {
    if (geometry::signedVolume(m) < 0)
      for (auto& t : m.triangles) std::swap(t[1], t[2]);
  };
  outward(outer);
  for (auto& m : inners) outward(m);
  std::vector<const Mesh*> all{&outer};
  for (const auto& m : inners) all.push_back(&m);
  mImpl->combined = outer;
  mImpl->combined.normals.clear();
  mImpl->combined.colors.clear();
  mImpl->combined.uvs.clear();
  mImpl->combined.groupNames.clear();
  mImpl->combined.groups.assign(outer.triangles.size(), kGroupOuter);
  for (std::size_t i = 0; i < inners.size(); ++i) {
    const Vec3 probe = inners[i].positions[inners[i].triangles[0][0]];
    if (geometry::windingNumber(outer, probe) < 0.5)
      throw Error(ErrorCode::InvalidArgument, "inner mesh " + std::to_string(i + 1) + " is not inside the outer mesh");
    int depth = 0;
    for (std::size_t j = 0; j < all.size(); ++j)
      if (j != i + 1 && geometry::windingNumber(*all[j], probe) > 0.5) ++depth;
    Mesh m = inners[i];
    if (depth % 2 == 1)
      for (auto& t : m.triangles) std::swap(t[1], t[2]);
    m.normals.clear();
    m.colors.clear();
    m.uvs.clear();
    m.groups.assign(m.triangles.size(), kGroupInner);
    m.groupNames.clear();
    mImpl->combined.append(m);
    mImpl->innerOfTriangle.insert(mImpl->innerOfTriangle.end(), m.triangles.size(), std::uint32_t(i));
  }
  mImpl->combinedEdges = buildEdgeTable(mImpl->combined);
  for (auto& m : inners) {
    m.normals.clear();
    m.colors.clear();
    m.uvs.clear();
    m.groupNames.clear();
    m.groups.assign(m.triangles.size(), kGroupOuter);
    mImpl->innerEdges.push_back(buildEdgeTable(m));
  }
  mImpl->inners = std::move(inners);
}

PlaneCutter::~PlaneCutter() = default;
PlaneCutter::PlaneCutter(PlaneCutter&&) noexcept = default;
PlaneCutter& PlaneCutter::operator=(PlaneCutter&&) noexcept = default;

std::size_t PlaneCutter::innerCount() const { return mImpl->inners.size(); }

CutResult PlaneCutter::cut(const std::vector<Plane>& planes, const CutOptions& options) const {
  CutResult r;
  cut(planes, options, r);
  return r;
}

void PlaneCutter::cut(std::span<const Plane> planes, const CutOptions& options, CutResult& r) const {
  if (planes.empty() || planes.size() > 3)
    throw Error(ErrorCode::InvalidArgument, "a cut takes 1 to 3 planes, got " + std::to_string(planes.size()));
  std::array<PlaneFrame, 3> frames;
  for (std::size_t p = 0; p < planes.size(); ++p) {
    try {
      frames[p] = planeFrame(planes[p]);
    } catch (const Error& e) {
      throw Error(ErrorCode::InvalidArgument, "plane " + std::to_string(p + 1) + ": " + e.what());
    }
  }
  Impl& m = *mImpl;
  r.frames.assign(frames.begin(), frames.begin() + std::ptrdiff_t(planes.size()));
  r.stats = CapStats{};
  cutByPlanes(m.combined, m.combinedEdges, planes, r.stats, m.ws);
  // The solid and the workspace trade buffers (both hold the largest mesh of the cut).
  std::swap(r.solid, m.ws.cur);
  // Each inner solid has buffers of its own, lent to the result and taken back on the next cut.
  for (std::size_t k = 0; k < r.inner.size(); ++k)
    if (r.innerIndex[k] < m.innerBuffers.size()) m.innerBuffers[r.innerIndex[k]] = std::move(r.inner[k]);
  r.inner.clear();
  r.innerIndex.clear();
  if (!options.fillInner) return;
  m.innerBuffers.resize(m.inners.size());
  for (std::size_t i = 0; i < m.inners.size(); ++i) {
    CapStats ignored;
    const Mesh& solid = cutByPlanes(m.inners[i], m.innerEdges[i], planes, ignored, m.ws);
    if (solid.empty()) continue;
    copyInto(solid, m.innerBuffers[i]);
    r.inner.push_back(std::move(m.innerBuffers[i]));
    r.innerIndex.push_back(i);
  }
}

CutResult cutMeshes(const Mesh& outer, const std::vector<Mesh>& inners, const std::vector<Plane>& planes, const CutOptions& options) {
  return PlaneCutter(outer, inners).cut(planes, options);
}

Mesh cutAndCap(const Mesh& closedMesh, const Plane& plane, CapStats* stats) {
  CapStats local;
  Workspace ws;
  Mesh m = closedMesh;
  m.normals.clear();
  m.colors.clear();
  m.uvs.clear();
  m.groupNames.clear();
  if (m.groups.size() != m.triangles.size()) m.groups.assign(m.triangles.size(), kGroupOuter);
  cutByPlanes(m, buildEdgeTable(m), std::span<const Plane>(&plane, 1), stats ? *stats : local, ws);
  return std::move(ws.cur);
}

}  // namespace cutaway::cut
