#include "cutaway/cut/plane_cut.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "cutaway/cut/cap_loops.h"
#include "cutaway/cut/plane_split.h"
#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/geometry/triangulate.h"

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
    mS.edgeOut.assign(mEdges.edgeCount, kNone);
    if (!mLast) {
      next.positions.assign(mIn.mesh.positions.begin(), mIn.mesh.positions.end());
      mOut.onPlane.assign(mOnPlane.begin(), mOnPlane.end());
    } else {
      mS.vertexOut.assign(mIn.mesh.positions.size(), kNone);
    }
    mNextEdges.cornerEdge.clear();
    mLocalEdge = std::uint32_t(2 * mEdges.edgeCount);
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
// construction. The result is left in ws.cur (valid until the next call), each plane's loops
// in ws.loops.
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
  for (auto& m : inners) {
    m.clearAttributes();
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
  m.clearAttributes(geometry::KeepGroups::Yes);
  if (m.groups.size() != m.triangles.size()) m.groups.assign(m.triangles.size(), kGroupOuter);
  cutByPlanes(m, buildEdgeTable(m), std::span<const Plane>(&plane, 1), stats ? *stats : local, ws);
  return std::move(ws.cur.mesh);
}

PlaneLoops sectionLoops(const Mesh& closedMesh, const Plane& plane, std::vector<Vec3>* sectionMesh) {
  planeFrame(plane);  // throws for a degenerate plane
  geometry::requireClosedManifold(closedMesh, "mesh");
  CapStats stats;
  Workspace ws;
  cutByPlanes(closedMesh, buildEdgeTable(closedMesh), std::span<const Plane>(&plane, 1), stats, ws);
  if (sectionMesh) *sectionMesh = std::move(ws.cur.mesh.positions);
  return std::move(ws.loops[0]);
}

}  // namespace cutaway::cut
