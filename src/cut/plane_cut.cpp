#include "cutaway/cut/plane_cut.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>

#include "cutaway/cut/cap_loops.h"
#include "cutaway/cut/plane_split.h"
#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/geometry/triangulate.h"
#include "cutaway/memory.h"

namespace cutaway::cut {

using geometry::Mesh;

namespace {

constexpr std::uint32_t kNone = UINT32_MAX;
// Marks a polygon corner that is already an output index (a split point), not an input vertex.
constexpr std::uint32_t kPointBit = 0x80000000u;

}  // namespace

// ---------------------------------------------------------------- step 1: the plane passes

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

namespace {

// One plane pass (splitByPlane): the state shared by its steps, so that each reads as a short
// function instead of a lambda capturing everything.
class PlanePass {
 public:
  PlanePass(const SplitMesh& in, const EdgeTable& edges, std::size_t index, bool last, std::uint8_t allSides, SplitMesh& out,
            EdgeTable& nextEdges, CapStats& stats, SplitScratch& scratch)
      : mIn(in), mEdges(edges), mBit(std::uint8_t(1u << index)), mLast(last), mAllSides(allSides), mOut(out), mNextEdges(nextEdges),
        mStats(stats), mS(scratch), mOnPlane(scratch.onPlane) {}

  void run(const Vec3& n, double d, double eps) {
    signedDistances(n, d, eps);
    startOutput();
    for (std::uint32_t t = 0; t < mIn.mesh.triangles.size(); ++t) splitTriangle(t, n);
    if (!mLast) mNextEdges.edgeCount = mLocalEdge;
  }

 private:
  // Signed distance of every vertex; values within eps are on the plane (snapped per vertex,
  // which keeps the topology consistent).
  void signedDistances(const Vec3& n, double d, double eps) {
    const auto& positions = mIn.mesh.positions;
    reservePrefaulted(mS.s, positions.size());
    mS.s.resize(positions.size());
    mOnPlane.assign(mIn.onPlane.begin(), mIn.onPlane.end());
    for (std::size_t v = 0; v < positions.size(); ++v) {
      const double s = n.dot(positions[v]) + d;
      if (std::abs(s) <= eps) mOnPlane[v] |= mBit;
      mS.s[v] = (mOnPlane[v] & mBit) ? 0.0 : s;
    }
  }

  // Earlier passes keep every vertex (later passes still split them); the last pass keeps only
  // the vertices its triangles use, which also compacts the result.
  void startOutput() {
    Mesh& next = mOut.mesh;
    next.clearAttributes();
    next.positions.clear();
    next.triangles.clear();
    next.groups.clear();
    mOut.onPlane.clear();
    mOut.side.clear();
    reservePrefaulted(mS.edgeOut, mEdges.edgeCount);
    mS.edgeOut.assign(mEdges.edgeCount, kNone);
    // Room for the whole input and some split points and triangles up front, its pages mapped
    // at once: growing by doubling copied a million-triangle mesh several times over on a first
    // cut (a one-shot `cutaway cut`), and on a virtual machine each first write to a page traps.
    // Reserved before the earlier passes copy the vertices in (after, it would copy them again).
    const std::size_t vertices = mIn.mesh.positions.size() + mIn.mesh.positions.size() / 16 + 64;
    reservePrefaulted(next.positions, vertices);
    reservePrefaulted(mOut.onPlane, vertices);
    if (!mLast) {
      next.positions.assign(mIn.mesh.positions.begin(), mIn.mesh.positions.end());
      mOut.onPlane.assign(mOnPlane.begin(), mOnPlane.end());
    } else {
      reservePrefaulted(mS.vertexOut, mIn.mesh.positions.size());
      mS.vertexOut.assign(mIn.mesh.positions.size(), kNone);
    }
    mNextEdges.cornerEdge.clear();
    mLocalEdge = std::uint32_t(2 * mEdges.edgeCount);
    const std::size_t triangles = mIn.mesh.triangles.size() + mIn.mesh.triangles.size() / 16 + 64;
    reservePrefaulted(next.triangles, triangles);
    reservePrefaulted(next.groups, triangles);
    reservePrefaulted(mOut.side, triangles);
    if (!mLast) reservePrefaulted(mNextEdges.cornerEdge, 3 * triangles);
  }

  std::uint32_t vertex(std::uint32_t v) {
    if (!mLast) return v;
    if (mS.vertexOut[v] == kNone) {
      mS.vertexOut[v] = std::uint32_t(mOut.mesh.positions.size());
      mOut.mesh.positions.push_back(mIn.mesh.positions[v]);
      mOut.onPlane.push_back(mOnPlane[v]);
    }
    return mS.vertexOut[v];
  }

  // The split point on edge e (a, b), created once for both of its triangles.
  std::uint32_t edgePoint(std::uint32_t e, std::uint32_t a, std::uint32_t b) {
    if (mS.edgeOut[e] == kNone) {
      // Interpolate from the lower index so both triangles of the edge compute the same point.
      if (a > b) std::swap(a, b);
      const auto& positions = mIn.mesh.positions;
      const double sa = mS.s[a], sb = mS.s[b];
      const Vec3 q = positions[a] + (positions[b] - positions[a]) * (sa / (sa - sb));
      mS.edgeOut[e] = std::uint32_t(mOut.mesh.positions.size());
      mOut.mesh.positions.push_back(q);
      // On every plane both edge ends are on, and on this one.
      mOut.onPlane.push_back(std::uint8_t((mOnPlane[a] & mOnPlane[b]) | mBit));
      ++mStats.intersectionPoints;
    }
    return mS.edgeOut[e];
  }

  // Adds polygon `poly` (3 or 4 corners, a fan) with the edge ids `polyEdges` of its sides.
  void emit(const std::uint32_t* poly, const std::uint32_t* polyEdges, int n, std::uint32_t group, std::uint8_t mask) {
    if (mLast && mask == mAllSides) return;  // inside the removed region
    std::uint32_t v[4];
    for (int k = 0; k < n; ++k) v[k] = poly[k] & kPointBit ? poly[k] & ~kPointBit : vertex(poly[k]);
    const std::uint32_t diagonal = !mLast && n == 4 ? mLocalEdge++ : kNone;
    for (int k = 1; k + 1 < n; ++k) {
      mOut.mesh.triangles.push_back({v[0], v[k], v[k + 1]});
      mOut.mesh.groups.push_back(group);
      mOut.side.push_back(mask);
      if (!mLast)
        mNextEdges.cornerEdge.insert(mNextEdges.cornerEdge.end(),
                                     {k == 1 ? polyEdges[0] : diagonal, polyEdges[k], k + 2 == n ? polyEdges[n - 1] : diagonal});
    }
  }

  // The next pass's edge ids of a polygon's sides. Corners' sources: input vertex tri[k] (k),
  // or the point on input edge k (k + 4).
  void polygonEdges(const std::uint8_t* from, int n, std::uint32_t t, const Tri& tri, std::uint32_t chord, std::uint32_t* out) const {
    for (int c = 0; c < n; ++c) {
      const int x = from[c], y = from[(c + 1) % n];
      const std::uint32_t e = mEdges.cornerEdge[3 * t + std::uint32_t(x & 3)];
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
  }

  void splitTriangle(std::uint32_t t, const Vec3& n) {
    const Tri& tri = mIn.mesh.triangles[t];
    const double s0 = mS.s[tri[0]], s1 = mS.s[tri[1]], s2 = mS.s[tri[2]];
    const std::uint32_t group = mIn.mesh.groups[t];
    const std::uint8_t mask = mIn.side[t];
    std::uint32_t wholeEdges[3];
    if (!mLast)
      for (int k = 0; k < 3; ++k) wholeEdges[k] = 2 * mEdges.cornerEdge[3 * t + std::uint32_t(k)];
    if (s0 >= 0 && s1 >= 0 && s2 >= 0 && !(s0 == 0 && s1 == 0 && s2 == 0)) {
      emit(tri.data(), wholeEdges, 3, group, std::uint8_t(mask | mBit));
      return;
    }
    if (s0 <= 0 && s1 <= 0 && s2 <= 0) {
      bool up = false;
      if (s0 == 0 && s1 == 0 && s2 == 0) {
        // A face lying in the plane bounds the material below it only if it faces up.
        const auto& p = mIn.mesh.positions;
        const Vec3 fn = (p[tri[1]] - p[tri[0]]).cross(p[tri[2]] - p[tri[0]]);
        up = fn.dot(n) <= 0;
      }
      emit(tri.data(), wholeEdges, 3, group, up ? std::uint8_t(mask | mBit) : mask);
      return;
    }
    std::uint32_t below[4], above[4], belowEdges[4], aboveEdges[4];
    std::uint8_t belowFrom[4], aboveFrom[4];
    int nb = 0, na = 0;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
      const double sa = mS.s[a], sb = mS.s[b];
      if (sa <= 0) belowFrom[nb] = std::uint8_t(k), below[nb++] = a;
      if (sa >= 0) aboveFrom[na] = std::uint8_t(k), above[na++] = a;
      if ((sa < 0 && sb > 0) || (sa > 0 && sb < 0)) {
        const std::uint32_t q = edgePoint(mEdges.cornerEdge[3 * t + k], a, b) | kPointBit;
        belowFrom[nb] = aboveFrom[na] = std::uint8_t(k + 4);
        below[nb++] = q;
        above[na++] = q;
      }
    }
    if (!mLast) {  // the cut segment is the one edge both polygons share
      const std::uint32_t chord = mLocalEdge++;
      polygonEdges(belowFrom, nb, t, tri, chord, belowEdges);
      polygonEdges(aboveFrom, na, t, tri, chord, aboveEdges);
    }
    if (nb >= 3) emit(below, belowEdges, nb, group, mask);
    if (na >= 3) emit(above, aboveEdges, na, group, std::uint8_t(mask | mBit));
  }

  const SplitMesh& mIn;
  const EdgeTable& mEdges;
  const std::uint8_t mBit;
  const bool mLast;
  const std::uint8_t mAllSides;
  SplitMesh& mOut;
  EdgeTable& mNextEdges;
  CapStats& mStats;
  SplitScratch& mS;
  std::vector<std::uint8_t>& mOnPlane;  // the input's bits with this plane's added
  std::uint32_t mLocalEdge = 0;
};

}  // namespace

void splitByPlane(const SplitMesh& in, const EdgeTable& edges, const Vec3& n, double d, double eps, std::size_t index, bool last,
                  std::uint8_t allSides, SplitMesh& out, EdgeTable& nextEdges, CapStats& stats, SplitScratch& scratch) {
  PlanePass(in, edges, index, last, allSides, out, nextEdges, stats, scratch).run(n, d, eps);
}

// ---------------------------------------------------------------- the cap steps

void collectCapEdges(const std::vector<Tri>& triangles, std::size_t vertexCount, const std::vector<std::uint8_t>& onPlane, std::size_t index,
                     std::vector<Edge>& out, CapScratch& s) {
  const auto bit = std::uint8_t(1u << index);
  auto& pe = s.planeEdges;
  pe.clear();
  for (const auto& tri : triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
      if ((onPlane[a] & bit) && (onPlane[b] & bit)) pe.push_back({a, b});
    }
  // Net the directions of equal edges: an edge and its twin cancel.
  const std::size_t distinct = groupEdges(
      pe.size(), vertexCount, [&](std::size_t e) { return std::min(pe[e][0], pe[e][1]); },
      [&](std::size_t e) { return std::max(pe[e][0], pe[e][1]); }, s.buckets, s.group);
  s.net.assign(distinct, 0);
  s.first.assign(distinct, kNone);  // an edge of each group
  for (std::size_t e = 0; e < pe.size(); ++e) {
    s.net[s.group[e]] += pe[e][0] < pe[e][1] ? 1 : -1;
    if (s.first[s.group[e]] == kNone) s.first[s.group[e]] = std::uint32_t(e);
  }
  for (std::size_t g = 0; g < distinct; ++g) {
    const int net = s.net[g];
    if (net > 1 || net < -1) throw Error(ErrorCode::InvalidArgument, "cut: the mesh is not manifold along plane " + std::to_string(index + 1));
    const auto& edge = pe[s.first[g]];
    const std::uint32_t lo = std::min(edge[0], edge[1]), hi = std::max(edge[0], edge[1]);
    if (net != 0) out.push_back(net > 0 ? Edge{hi, lo} : Edge{lo, hi});
  }
}

void chainLoops(std::span<const Edge> edges, const std::vector<Vec3>& positions, const PlaneFrame& frame, std::size_t index, PlaneLoops& out,
                CapScratch& s) {
  out.clear();
  if (edges.empty()) return;
  // Chain by start vertex: bucket the edges by it (linear), and take an unused edge from the
  // bucket of each loop's current end (pinch vertices have several).
  bucketByVertex(edges.size(), positions.size(), [&](std::size_t e) { return edges[e][0]; }, s.buckets);
  const auto& start = s.buckets.start;
  const auto& order = s.buckets.order;
  s.used.assign(edges.size(), 0);
  auto findFrom = [&](std::uint32_t v) -> std::size_t {
    for (std::uint32_t k = start[v]; k < start[v + 1]; ++k)
      if (!s.used[order[k]]) return order[k];
    return SIZE_MAX;
  };
  for (std::size_t first = 0; first < edges.size(); ++first) {
    if (s.used[first]) continue;
    const std::size_t begin = out.ids.size();
    std::size_t e = first;
    const std::uint32_t origin = edges[first][0];
    while (true) {
      s.used[e] = 1;
      out.ids.push_back(edges[e][0]);
      const std::uint32_t to = edges[e][1];
      if (to == origin) break;
      e = findFrom(to);
      if (e == SIZE_MAX)
        throw Error(ErrorCode::InvalidArgument, "cut: the section outline on plane " + std::to_string(index + 1) + " does not close (is the mesh closed?)");
    }
    const std::size_t count = out.ids.size() - begin;
    if (count < 3) {  // a sliver with no area
      out.ids.resize(begin);
      continue;
    }
    double area = 0;
    for (std::size_t a = begin; a < out.ids.size(); ++a) out.points.push_back(frame.to2d(positions[out.ids[a]]));
    for (std::size_t a = begin; a < out.ids.size(); ++a) {
      const Vec2 &u = out.points[a], &w = out.points[a + 1 < out.ids.size() ? a + 1 : begin];
      area += u.x() * w.y() - w.x() * u.y();
    }
    out.holes += area < 0;
    out.sizes.push_back(std::uint32_t(count));
  }
}

void triangulateCap(const PlaneLoops& loops, std::size_t index, geometry::LoopTriangulator& triangulator, std::vector<Tri>& scratch,
                    std::vector<Tri>& out) {
  if (loops.sizes.empty()) return;
  try {
    triangulator.triangulate(loops.points, loops.sizes, scratch);
  } catch (const Error& e) {
    throw Error(ErrorCode::InvalidArgument, "cut: cannot triangulate the cap on plane " + std::to_string(index + 1) + ": " + e.what());
  }
  for (const auto& t : scratch) out.push_back({loops.ids[t[0]], loops.ids[t[1]], loops.ids[t[2]]});
}

namespace {

struct PlaneData {
  Vec3 n;     // unit normal
  double d;   // offset for the unit normal
  PlaneFrame frame;
};

struct LineEntry {
  double t;
  std::uint32_t id;
};

// Everything a cut needs besides its input and output, kept from cut to cut so that a plane
// dragged over the same model allocates nothing once these have grown to its size.
struct Workspace {
  SplitMesh cur, next;
  EdgeTable built, nextBuilt;  // the edge tables of later passes' meshes
  SplitScratch split;
  CapScratch cap;
  std::array<std::vector<Edge>, 3> capEdges;
  std::vector<LineEntry> line;
  std::array<PlaneLoops, 3> loops;
  std::vector<Tri> capTriangles;
  geometry::LoopTriangulator triangulator;
};

// The input as the first pass reads it: positions, triangles and groups, nothing on a plane.
void loadInput(const Mesh& in, SplitMesh& cur) {
  Mesh& m = cur.mesh;
  m.clearAttributes();
  reservePrefaulted(m.positions, in.positions.size());
  reservePrefaulted(m.triangles, in.triangles.size());
  reservePrefaulted(m.groups, in.triangles.size());
  m.positions.assign(in.positions.begin(), in.positions.end());
  m.triangles.assign(in.triangles.begin(), in.triangles.end());
  if (in.groups.size() == in.triangles.size())
    m.groups.assign(in.groups.begin(), in.groups.end());
  else
    m.groups.assign(in.triangles.size(), kGroupOuter);
  cur.onPlane.assign(m.positions.size(), 0);
  cur.side.assign(m.triangles.size(), 0);
}

// The cap edges where two caps meet: along the line of planes i and j, between the points where
// that line pierces the surface (and the corner of three planes), inside the material and on
// the removed region's face. May add the corner point to `cur`.
void collectPlaneLineEdges(std::span<const PlaneData> pd, SplitMesh& cur, Workspace& ws) {
  const std::size_t np = pd.size();
  auto& positions = cur.mesh.positions;
  auto& onPlane = cur.onPlane;
  std::uint32_t corner = kNone;
  if (np == 3) {
    Mat3 a;
    a << pd[0].n.transpose(), pd[1].n.transpose(), pd[2].n.transpose();
    if (std::abs(a.determinant()) > 1e-9) {
      const Vec3 c = a.partialPivLu().solve(Vec3(-pd[0].d, -pd[1].d, -pd[2].d));
      // Inside the material when an odd number of surface points lie before it on a line.
      const Vec3 dir = pd[1].n.cross(pd[0].n).normalized();
      int count = 0;
      for (std::size_t v = 0; v < positions.size(); ++v)
        if ((onPlane[v] & 3) == 3 && positions[v].dot(dir) < c.dot(dir)) ++count;
      if (count % 2 == 1) {
        corner = std::uint32_t(positions.size());
        positions.push_back(c);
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
      for (std::size_t v = 0; v < positions.size(); ++v)
        if ((onPlane[v] & both) == both) line.push_back({positions[v].dot(d), std::uint32_t(v)});
      std::sort(line.begin(), line.end(), [](const LineEntry& x, const LineEntry& y) { return x.t < y.t; });
      int parity = 0;
      for (std::size_t e = 0; e + 1 < line.size(); ++e) {
        if (line[e].id != corner) parity ^= 1;
        if (!parity) continue;
        const Vec3 mid = 0.5 * (positions[line[e].id] + positions[line[e + 1].id]);
        bool onFace = true;
        for (std::size_t k = 0; k < np; ++k)
          if (k != i && k != j && pd[k].n.dot(mid) + pd[k].d <= 0) onFace = false;
        if (onFace) ws.capEdges[i].push_back({line[e].id, line[e + 1].id});
      }
    }
}

// Cuts closed mesh `in` by the removed region R = intersection of the planes' positive sides:
// 1. every triangle is split by every plane in turn (splitByPlane), the last pass dropping the
//    triangles inside R;
// 2. each plane's cap edges are collected: where the kept surface ends on it
//    (collectCapEdges) and where two caps meet (collectPlaneLineEdges);
// 3. they are chained into loops (chainLoops) and
// 4. triangulated into the cap (triangulateCap).
// Points are created once per edge and plane, caps reuse the surface's boundary vertices and
// the points where two planes' lines pierce the surface, so the result is watertight by
// construction. Vertices within `eps` of a plane (onPlaneEps) are on it. The result is left in
// ws.cur (valid until the next call), each plane's loops in ws.loops.
// Signed distances this close to zero count as on a plane (snapped per vertex, which keeps the
// topology consistent): 1e-12 of the mesh's size.
double onPlaneEps(const Mesh& m) {
  const geometry::Box3 box = m.bounds();
  return 1e-12 * std::max(1.0, (box.hi - box.lo).norm());
}

// A plane with its normal made unit, as every pass and the caps' index read it.
PlaneData unitPlane(const Plane& plane) {
  const double len = plane.normal.norm();
  return {plane.normal / len, plane.offset / len, planeFrame(plane)};
}

const Mesh& cutByPlanes(const Mesh& in, const EdgeTable& firstEdges, std::span<const Plane> planes, double eps, CapStats& stats, Workspace& ws) {
  const std::size_t np = planes.size();
  std::array<PlaneData, 3> pd;
  for (std::size_t p = 0; p < np; ++p) pd[p] = unitPlane(planes[p]);
  const std::uint8_t allSides = std::uint8_t((1u << np) - 1);

  loadInput(in, ws.cur);
  for (std::size_t p = 0; p < np; ++p) {
    const EdgeTable& edges = p == 0 ? firstEdges : ws.built;  // later ones derived by the pass before
    splitByPlane(ws.cur, edges, pd[p].n, pd[p].d, eps, p, p + 1 == np, allSides, ws.next, ws.nextBuilt, stats, ws.split);
    std::swap(ws.cur, ws.next);
    if (p + 1 < np) std::swap(ws.built, ws.nextBuilt);
  }

  for (auto& c : ws.capEdges) c.clear();
  for (std::size_t i = 0; i < np; ++i)
    collectCapEdges(ws.cur.mesh.triangles, ws.cur.mesh.positions.size(), ws.cur.onPlane, i, ws.capEdges[i], ws.cap);
  if (np > 1) collectPlaneLineEdges(std::span<const PlaneData>(pd.data(), np), ws.cur, ws);

  Mesh& cur = ws.cur.mesh;
  for (std::size_t i = 0; i < np; ++i) {
    PlaneLoops& loops = ws.loops[i];
    chainLoops(ws.capEdges[i], cur.positions, pd[i].frame, i, loops, ws.cap);
    stats.loops += loops.loopCount();
    stats.holes += loops.holes;
    const std::size_t before = cur.triangles.size();
    triangulateCap(loops, i, ws.triangulator, ws.capTriangles, cur.triangles);
    cur.groups.insert(cur.groups.end(), cur.triangles.size() - before, kGroupCap + std::uint32_t(i));
    stats.capTriangles += cur.triangles.size() - before;
  }
  return cur;
}

// Copies a mesh into `out`, reusing out's buffers.
void copyInto(const Mesh& m, Mesh& out) {
  out.clearAttributes();
  out.positions.assign(m.positions.begin(), m.positions.end());
  out.triangles.assign(m.triangles.begin(), m.triangles.end());
  out.groups.assign(m.groups.begin(), m.groups.end());
}

}  // namespace

// ---------------------------------------------------------------- the caps alone (a dragged plane)

namespace {

// The triangles of a mesh by their extent along one direction `axis`: bucket b holds every
// triangle whose extent (relative to `center`) overlaps [mLo + b w, mLo + (b + 1) w). A plane
// whose unit normal n is near the axis only meets triangles whose extent reaches within
// |n - axis| R of its offset, R the mesh's radius about the center.
class SlabIndex {
 public:
  bool built() const { return !mStart.empty(); }
  const Vec3& axis() const { return mAxis; }
  double radius() const { return mRadius; }

  // Buckets about as wide as the triangles' mean extent along the axis (each triangle in one
  // to three of them), widened while slivers would make the entries more than 8 per triangle.
  // A mesh whose size overflows a double gets one bucket.
  void build(const Mesh& m, const Vec3& axis) {
    mAxis = axis;
    const geometry::Box3 box = m.bounds();
    mCenter = box.center();
    mRadius = 0;
    for (const Vec3& p : m.positions) mRadius = std::max(mRadius, (p - mCenter).norm());
    double extent = 0;
    for (const Tri& tri : m.triangles) {
      const auto [lo, hi] = span(m, tri);
      extent += hi - lo;
    }
    extent /= double(std::max<std::size_t>(1, m.triangles.size()));
    std::size_t buckets = 1;
    if (std::isfinite(mRadius) && mRadius > 0 && extent > 0) buckets = std::size_t(std::clamp(2 * mRadius / extent, 1.0, double(1u << 20)));
    mLo = -mRadius;
    while (true) {
      mWidth = buckets > 1 ? 2 * mRadius / double(buckets) : 0;
      mStart.assign(buckets + 1, 0);
      std::size_t entries = 0;
      forEachBucket(m, [&](std::uint32_t, std::size_t) { ++entries; });
      if (buckets == 1 || entries <= 8 * m.triangles.size()) break;
      buckets = std::max<std::size_t>(1, buckets / 4);
    }
    forEachBucket(m, [&](std::uint32_t, std::size_t b) { ++mStart[b + 1]; });
    for (std::size_t b = 0; b + 1 < mStart.size(); ++b) mStart[b + 1] += mStart[b];
    mTriangles.resize(mStart.back());
    mCursor.assign(mStart.begin(), mStart.end() - 1);
    forEachBucket(m, [&](std::uint32_t t, std::size_t b) { mTriangles[mCursor[b]++] = t; });
  }

  // Appends to `out` the triangles whose extent reaches within `slack` of where the plane
  // n . x + d = 0 (n unit, n . axis > 0) crosses the axis through the center, skipping and
  // marking those whose stamp is `epoch` already.
  void addCandidates(const Vec3& n, double d, double slack, std::vector<std::uint32_t>& stamp, std::uint32_t epoch,
                     std::vector<std::uint32_t>& out) const {
    const double t0 = -(n.dot(mCenter) + d);
    const double reach = (n - mAxis).norm() * mRadius + slack;
    const auto buckets = std::ptrdiff_t(mStart.size() - 1);
    std::ptrdiff_t b0 = std::max<std::ptrdiff_t>(0, bucketOf(t0 - reach));
    std::ptrdiff_t b1 = std::min<std::ptrdiff_t>(buckets - 1, bucketOf(t0 + reach));
    if (!std::isfinite(t0) || !std::isfinite(reach)) b0 = 0, b1 = buckets - 1;  // no bound: every triangle
    for (std::ptrdiff_t b = b0; b <= b1; ++b)
      for (std::uint32_t k = mStart[std::size_t(b)]; k < mStart[std::size_t(b) + 1]; ++k) {
        const std::uint32_t t = mTriangles[k];
        if (stamp[t] == epoch) continue;
        stamp[t] = epoch;
        out.push_back(t);
      }
  }

 private:
  // The bucket of axis coordinate x, -1 below the first and size() - 1 past the last; with
  // one bucket (mWidth 0) always 0.
  std::ptrdiff_t bucketOf(double x) const {
    if (!(mWidth > 0)) return 0;
    const double b = std::floor((x - mLo) / mWidth);
    if (std::isnan(b)) return 0;
    return std::ptrdiff_t(std::clamp(b, -1.0, double(mStart.size() - 1)));
  }

  std::pair<double, double> span(const Mesh& m, const Tri& tri) const {
    double lo = 1e300, hi = -1e300;
    for (auto v : tri) {
      const double x = mAxis.dot(m.positions[v] - mCenter);
      lo = std::min(lo, x), hi = std::max(hi, x);
    }
    return {lo, hi};
  }

  template <class F>
  void forEachBucket(const Mesh& m, F&& f) const {
    const auto last = std::ptrdiff_t(mStart.size() - 2);
    for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
      const auto [lo, hi] = span(m, m.triangles[t]);
      const std::ptrdiff_t b0 = std::clamp<std::ptrdiff_t>(bucketOf(lo), 0, last), b1 = std::clamp<std::ptrdiff_t>(bucketOf(hi), 0, last);
      for (std::ptrdiff_t b = b0; b <= b1; ++b) f(t, std::size_t(b));
    }
  }

  Vec3 mAxis = Vec3::Zero(), mCenter = Vec3::Zero();
  double mRadius = 0, mLo = 0, mWidth = 1;
  std::vector<std::uint32_t> mStart, mTriangles, mCursor;
};

// The caps' working state: the index, the triangles touching the planes as a mesh of their
// own (vertices numbered in the input's order, so the cut of it numbers, chains and
// triangulates the cap points exactly as the full cut does) and that cut's workspace.
struct CapsWorkspace {
  std::array<SlabIndex, 3> indexes;  // up to one per plane direction
  std::array<std::uint64_t, 3> lastUse{};  // when each index last served, to replace the oldest
  std::uint64_t clock = 0;
  std::vector<std::uint32_t> stamp;  // per input triangle: the round that offered it
  std::uint32_t epoch = 0;
  std::vector<std::uint32_t> candidates, used, vertexMap, capVertex;
  Mesh touched;
  Workspace ws;
};

// The index whose axis is within about 3 degrees of unit normal n (either way), built along n
// in place of the longest unused one when there is none.
const SlabIndex& indexFor(const Mesh& in, const Vec3& n, CapsWorkspace& cw) {
  const double nearCos = std::cos(0.05);
  std::size_t pick = SIZE_MAX;
  for (std::size_t k = 0; k < cw.indexes.size() && pick == SIZE_MAX; ++k)
    if (cw.indexes[k].built() && std::abs(n.dot(cw.indexes[k].axis())) > nearCos) pick = k;
  if (pick == SIZE_MAX) {
    pick = std::size_t(std::min_element(cw.lastUse.begin(), cw.lastUse.end()) - cw.lastUse.begin());
    cw.indexes[pick].build(in, n);
  }
  cw.lastUse[pick] = ++cw.clock;
  return cw.indexes[pick];
}

// The triangles of `in` that touch one of the planes (a vertex within eps of it or vertices on
// both sides), ascending, into cw.candidates. Returns how many the indexes offered.
std::size_t touchingTriangles(const Mesh& in, std::span<const PlaneData> pd, double eps, CapsWorkspace& cw) {
  cw.candidates.clear();
  if (cw.stamp.size() != in.triangles.size()) cw.stamp.assign(in.triangles.size(), 0), cw.epoch = 0;
  if (++cw.epoch == 0) {  // wrapped: clear the stamps
    std::fill(cw.stamp.begin(), cw.stamp.end(), 0);
    cw.epoch = 1;
  }
  for (const PlaneData& p : pd) {
    const SlabIndex& index = indexFor(in, p.n, cw);
    // The axis may point either way along the plane's normal: the same plane.
    const bool flip = p.n.dot(index.axis()) < 0;
    const double slack = 1e-9 * index.radius() + 2 * eps;
    index.addCandidates(flip ? Vec3(-p.n) : p.n, flip ? -p.d : p.d, slack, cw.stamp, cw.epoch, cw.candidates);
  }
  const std::size_t offered = cw.candidates.size();
  std::size_t kept = 0;
  for (const std::uint32_t t : cw.candidates) {
    bool touches = false;
    for (const PlaneData& p : pd) {
      double lo = 1e300, hi = -1e300;
      for (auto v : in.triangles[t]) {
        const double s = p.n.dot(in.positions[v]) + p.d;
        lo = std::min(lo, s), hi = std::max(hi, s);
      }
      // Twice the pass's tolerance: a triangle kept in excess changes nothing, so the test need
      // not round exactly as the pass does.
      touches = touches || (lo <= 2 * eps && hi >= -2 * eps);
    }
    if (touches) cw.candidates[kept++] = t;
  }
  cw.candidates.resize(kept);
  std::sort(cw.candidates.begin(), cw.candidates.end());
  return offered;
}

// The touching triangles as a mesh (groups kept), their vertices numbered in ascending input
// order; cw.used lists the input vertex of each.
void touchedMesh(const Mesh& in, CapsWorkspace& cw) {
  cw.used.clear();
  for (const std::uint32_t t : cw.candidates)
    for (auto v : in.triangles[t]) cw.used.push_back(v);
  std::sort(cw.used.begin(), cw.used.end());
  cw.used.erase(std::unique(cw.used.begin(), cw.used.end()), cw.used.end());
  if (cw.vertexMap.size() != in.positions.size()) cw.vertexMap.assign(in.positions.size(), kNone);
  Mesh& m = cw.touched;
  m.clearAttributes();
  m.positions.clear();
  m.triangles.clear();
  m.groups.clear();
  for (std::size_t k = 0; k < cw.used.size(); ++k) {
    cw.vertexMap[cw.used[k]] = std::uint32_t(k);
    m.positions.push_back(in.positions[cw.used[k]]);
  }
  for (const std::uint32_t t : cw.candidates) {
    const Tri& tri = in.triangles[t];
    m.triangles.push_back({cw.vertexMap[tri[0]], cw.vertexMap[tri[1]], cw.vertexMap[tri[2]]});
    m.groups.push_back(in.groups[t]);
  }
  for (const std::uint32_t v : cw.used) cw.vertexMap[v] = kNone;  // ready for the next call
}

// The cap triangles of the cut mesh `cut` (groups kGroupCap and up) into `caps`, with only
// their vertices.
void extractCaps(const Mesh& cut, std::vector<std::uint32_t>& capVertex, Mesh& caps) {
  caps.clearAttributes();
  caps.positions.clear();
  caps.triangles.clear();
  caps.groups.clear();
  capVertex.assign(cut.positions.size(), kNone);
  for (std::size_t t = 0; t < cut.triangles.size(); ++t) {
    if (cut.groups[t] < kGroupCap) continue;
    Tri out;
    for (int k = 0; k < 3; ++k) {
      std::uint32_t& id = capVertex[cut.triangles[t][k]];
      if (id == kNone) {
        id = std::uint32_t(caps.positions.size());
        caps.positions.push_back(cut.positions[cut.triangles[t][k]]);
      }
      out[k] = id;
    }
    caps.triangles.push_back(out);
    caps.groups.push_back(cut.groups[t]);
  }
}

}  // namespace

struct PlaneCutter::Impl {
  Mesh combined;  // outer + inners, inners oriented by nesting parity; groups per CutGroup
  EdgeTable combinedEdges;
  double combinedEps = 0;  // onPlaneEps(combined)
  std::vector<Mesh> inners;  // outward oriented, for fillInner
  std::vector<EdgeTable> innerEdges;
  std::vector<double> innerEps;
  std::vector<std::uint32_t> innerOfTriangle;
  Workspace ws;
  std::vector<Mesh> innerBuffers;  // each inner solid's buffers between cuts
  CapsWorkspace caps;
};

PlaneCutter::PlaneCutter(Mesh outer, std::vector<Mesh> inners) : mImpl(std::make_unique<Impl>()) {
  geometry::requireClosedManifold(outer, "outer mesh");
  for (std::size_t i = 0; i < inners.size(); ++i) geometry::requireClosedManifold(inners[i], "inner mesh " + std::to_string(i + 1));
  prepare(std::move(outer), std::move(inners));
}

PlaneCutter::PlaneCutter(Mesh outer, std::vector<Mesh> inners, Checked) : mImpl(std::make_unique<Impl>()) {
  prepare(std::move(outer), std::move(inners));
}

void PlaneCutter::prepare(Mesh outer, std::vector<Mesh> inners) {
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
  mImpl->combined.clearAttributes();
  mImpl->combined.groups.assign(outer.triangles.size(), kGroupOuter);
  // The cavity walls an earlier cut left in the outer mesh stay walls (its old caps become
  // outer surface): a later cut still finds the hull around a region in that cavity.
  if (outer.groups.size() == outer.triangles.size())
    for (std::size_t t = 0; t < outer.triangles.size(); ++t)
      if (outer.groups[t] == kGroupInner) mImpl->combined.groups[t] = kGroupInner;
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
    m.clearAttributes();
    m.groups.assign(m.triangles.size(), kGroupInner);
    mImpl->combined.append(m);
    mImpl->innerOfTriangle.insert(mImpl->innerOfTriangle.end(), m.triangles.size(), std::uint32_t(i));
  }
  mImpl->combinedEdges = buildEdgeTable(mImpl->combined);
  mImpl->combinedEps = onPlaneEps(mImpl->combined);
  for (auto& m : inners) {
    m.clearAttributes();
    m.groups.assign(m.triangles.size(), kGroupOuter);
    mImpl->innerEdges.push_back(buildEdgeTable(m));
    mImpl->innerEps.push_back(onPlaneEps(m));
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

namespace {
// The frames of 1 to 3 planes; throws naming a bad count or plane.
void planeFrames(std::span<const Plane> planes, std::vector<PlaneFrame>& frames) {
  if (planes.empty() || planes.size() > 3)
    throw Error(ErrorCode::InvalidArgument, "a cut takes 1 to 3 planes, got " + std::to_string(planes.size()));
  std::array<PlaneFrame, 3> f;
  for (std::size_t p = 0; p < planes.size(); ++p) {
    try {
      f[p] = planeFrame(planes[p]);
    } catch (const Error& e) {
      throw Error(ErrorCode::InvalidArgument, "plane " + std::to_string(p + 1) + ": " + e.what());
    }
  }
  frames.assign(f.begin(), f.begin() + std::ptrdiff_t(planes.size()));
}
}  // namespace

void PlaneCutter::cut(std::span<const Plane> planes, const CutOptions& options, CutResult& r) const {
  planeFrames(planes, r.frames);
  Impl& m = *mImpl;
  r.stats = CapStats{};
  cutByPlanes(m.combined, m.combinedEdges, planes, m.combinedEps, r.stats, m.ws);
  // The solid and the workspace trade buffers (both hold the largest mesh of the cut).
  std::swap(r.solid, m.ws.cur.mesh);
  // Each inner solid has buffers of its own, lent to the result and taken back on the next cut.
  for (std::size_t k = 0; k < r.inner.size(); ++k)
    if (r.innerIndex[k] < m.innerBuffers.size()) m.innerBuffers[r.innerIndex[k]] = std::move(r.inner[k]);
  r.inner.clear();
  r.innerIndex.clear();
  if (!options.fillInner) return;
  m.innerBuffers.resize(m.inners.size());
  for (std::size_t i = 0; i < m.inners.size(); ++i) {
    CapStats ignored;
    const Mesh& solid = cutByPlanes(m.inners[i], m.innerEdges[i], planes, m.innerEps[i], ignored, m.ws);
    if (solid.empty()) continue;
    copyInto(solid, m.innerBuffers[i]);
    r.inner.push_back(std::move(m.innerBuffers[i]));
    r.innerIndex.push_back(i);
  }
}

void PlaneCutter::cutCaps(std::span<const Plane> planes, CapsResult& r) const {
  planeFrames(planes, r.frames);
  Impl& m = *mImpl;
  CapsWorkspace& cw = m.caps;
  std::array<PlaneData, 3> pd;
  for (std::size_t p = 0; p < planes.size(); ++p) pd[p] = unitPlane(planes[p]);
  r.candidateTriangles = touchingTriangles(m.combined, std::span<const PlaneData>(pd.data(), planes.size()), m.combinedEps, cw);
  r.touchedTriangles = cw.candidates.size();
  touchedMesh(m.combined, cw);
  r.stats = CapStats{};
  // The touched triangles' edge ids differ from the whole mesh's, but ids only pair the two
  // triangles of an edge; the order of everything the caps read is the input's.
  const Mesh& cutTouched = cutByPlanes(cw.touched, buildEdgeTable(cw.touched), planes, m.combinedEps, r.stats, cw.ws);
  extractCaps(cutTouched, cw.capVertex, r.caps);
}

CutResult cutMeshes(const Mesh& outer, const std::vector<Mesh>& inners, const std::vector<Plane>& planes, const CutOptions& options) {
  return PlaneCutter(outer, inners).cut(planes, options);
}

Mesh cutAndCap(const Mesh& closedMesh, const Plane& plane, CapStats* stats) {
  CapStats local;
  Workspace ws;
  Mesh m = closedMesh;
  m.clearAttributes(geometry::KeepGroups::Yes);
  if (m.groups.size() != m.triangles.size()) m.groups.assign(m.triangles.size(), kGroupOuter);
  cutByPlanes(m, buildEdgeTable(m), std::span<const Plane>(&plane, 1), onPlaneEps(m), stats ? *stats : local, ws);
  return std::move(ws.cur.mesh);
}

PlaneLoops sectionLoops(const Mesh& closedMesh, const Plane& plane, std::vector<Vec3>* sectionMesh) {
  planeFrame(plane);  // throws for a degenerate plane
  geometry::requireClosedManifold(closedMesh, "mesh");
  CapStats stats;
  Workspace ws;
  cutByPlanes(closedMesh, buildEdgeTable(closedMesh), std::span<const Plane>(&plane, 1), onPlaneEps(closedMesh), stats, ws);
  if (sectionMesh) *sectionMesh = std::move(ws.cur.mesh.positions);
  return std::move(ws.loops[0]);
}

}  // namespace cutaway::cut
