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

// Undirected edge id of each triangle corner k (edge tri[k] -> tri[k+1]); built once per mesh so
// that intersection points are keyed by mesh edge without hashing during a cut.
struct EdgeTable {
  std::vector<std::uint32_t> cornerEdge;
  std::size_t edgeCount = 0;
};

EdgeTable buildEdgeTable(const Mesh& m) {
  struct Use {
    std::uint64_t key;
    std::uint32_t corner;
  };
  std::vector<Use> uses;
  uses.reserve(m.triangles.size() * 3);
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
      uses.push_back({(std::uint64_t(std::min(a, b)) << 32) | std::max(a, b), 3 * t + std::uint32_t(k)});
    }
  std::sort(uses.begin(), uses.end(), [](const Use& x, const Use& y) { return x.key < y.key; });
  EdgeTable et;
  et.cornerEdge.resize(uses.size());
  for (std::size_t i = 0; i < uses.size(); ++i) {
    if (i > 0 && uses[i].key != uses[i - 1].key) ++et.edgeCount;
    et.cornerEdge[uses[i].corner] = std::uint32_t(et.edgeCount);
  }
  if (!uses.empty()) ++et.edgeCount;
  return et;
}

void requireClosed(const Mesh& m, const std::string& what) {
  try {
    m.validate();
  } catch (const Error& e) {
    throw Error(ErrorCode::InvalidArgument, what + ": " + e.what());
  }
  if (m.empty()) throw Error(ErrorCode::InvalidArgument, what + " has no triangles");
  auto t = geometry::analyzeTopology(m);
  if (!t.watertight())
    throw Error(ErrorCode::InvalidArgument, what + " is not closed (" + std::to_string(t.boundaryEdges) + " boundary edges, " +
                                                std::to_string(t.nonManifoldEdges) + " non-manifold edges)");
  if (!t.manifold())
    throw Error(ErrorCode::InvalidArgument, what + " is not manifold (" + std::to_string(t.nonManifoldVertices) +
                                                " non-manifold vertices, " + std::to_string(t.degenerateTriangles) + " degenerate triangles)");
  if (!t.oriented())
    throw Error(ErrorCode::InvalidArgument, what + " is not consistently oriented (" + std::to_string(t.misorientedEdges) + " edges)");
}

// Scratch buffers reused from cut to cut.
struct Workspace {
  std::vector<double> s;
  std::vector<std::uint32_t> vertexOut, edgeOut;
  std::vector<std::array<std::uint32_t, 2>> planeEdges;
  std::vector<std::array<std::uint32_t, 2>> capEdges;
  std::vector<char> used;
};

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

// Clips closed mesh `in` to the side n . x + d <= 0 and closes the opening with a cap on the
// plane (group capGroup). Output vertices are shared between the clipped surface and the cap,
// and every intersection point is created once per mesh edge, so the result is watertight by
// construction.
Mesh clipAndCap(const Mesh& in, const EdgeTable& et, const Plane& plane, std::uint32_t capGroup, CapStats& stats,
                Workspace& ws) {
  const PlaneFrame frame = planeFrame(plane);
  const double len = plane.normal.norm();
  const std::size_t nv = in.positions.size();
  geometry::Box3 box = in.bounds();
  // Values this close to zero are on the plane; snapping per vertex keeps the topology consistent.
  const double eps = 1e-12 * std::max(1.0, (box.hi - box.lo).norm());
  ws.s.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    double s = (plane.normal.dot(in.positions[v]) + plane.offset) / len;
    ws.s[v] = std::abs(s) <= eps ? 0.0 : s;
  }
  ws.vertexOut.assign(nv, kNone);
  ws.edgeOut.assign(et.edgeCount, kNone);
  ws.planeEdges.clear();
  Mesh out;
  out.positions.reserve(nv / 2 + 64);
  out.triangles.reserve(in.triangles.size() / 2 + 64);
  const bool hasGroups = !in.groups.empty();
  out.groups.reserve(out.triangles.capacity());
  std::vector<char> onPlane;  // per output vertex
  onPlane.reserve(out.positions.capacity());

  auto keptVertex = [&](std::uint32_t v) {
    if (ws.vertexOut[v] == kNone) {
      ws.vertexOut[v] = std::uint32_t(out.positions.size());
      out.positions.push_back(in.positions[v]);
      onPlane.push_back(ws.s[v] == 0.0);
    }
    return ws.vertexOut[v];
  };
  auto edgePoint = [&](std::uint32_t e, std::uint32_t a, std::uint32_t b) {
    if (ws.edgeOut[e] == kNone) {
      // Interpolate from the lower index so both triangles of the edge compute the same point.
      if (a > b) std::swap(a, b);
      const double sa = ws.s[a], sb = ws.s[b];
      const Vec3 p = in.positions[a] + (in.positions[b] - in.positions[a]) * (sa / (sa - sb));
      ws.edgeOut[e] = std::uint32_t(out.positions.size());
      out.positions.push_back(p);
      onPlane.push_back(1);
      ++stats.intersectionPoints;
    }
    return ws.edgeOut[e];
  };

  std::uint32_t poly[4];
  for (std::uint32_t t = 0; t < in.triangles.size(); ++t) {
    const Tri& tri = in.triangles[t];
    const double s0 = ws.s[tri[0]], s1 = ws.s[tri[1]], s2 = ws.s[tri[2]];
    if (s0 > 0 && s1 > 0 && s2 > 0) continue;
    const std::uint32_t group = hasGroups ? in.groups[t] : 0;
    int n = 0;
    if (s0 <= 0 && s1 <= 0 && s2 <= 0) {
      if (s0 == 0 && s1 == 0 && s2 == 0) {
        // A face lying in the plane bounds kept material only if it faces the removed side.
        const Vec3 fn = (in.positions[tri[1]] - in.positions[tri[0]]).cross(in.positions[tri[2]] - in.positions[tri[0]]);
        if (fn.dot(frame.n) <= 0) continue;
      }
      for (int k = 0; k < 3; ++k) poly[n++] = keptVertex(tri[k]);
    } else {
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
        const double sa = ws.s[a], sb = ws.s[b];
        if (sa <= 0) poly[n++] = keptVertex(a);
        if ((sa < 0 && sb > 0) || (sa > 0 && sb < 0)) poly[n++] = edgePoint(et.cornerEdge[3 * t + k], a, b);
      }
      if (n < 3) continue;  // only touches the plane at a vertex or an edge
    }
    for (int k = 1; k + 1 < n; ++k) {
      out.triangles.push_back({poly[0], poly[k], poly[k + 1]});
      out.groups.push_back(group);
    }
    for (int k = 0; k < n; ++k) {
      const std::uint32_t a = poly[k], b = poly[(k + 1) % n];
      if (onPlane[a] && onPlane[b]) ws.planeEdges.push_back({a, b});
    }
  }

  // Edges on the plane that the kept surface uses once are its boundary; twins cancel (two
  // kept faces meeting on the plane).
  auto key = [](const std::array<std::uint32_t, 2>& e) {
    return (std::uint64_t(std::min(e[0], e[1])) << 32) | std::max(e[0], e[1]);
  };
  std::sort(ws.planeEdges.begin(), ws.planeEdges.end(), [&](const auto& x, const auto& y) { return key(x) < key(y); });
  ws.capEdges.clear();
  for (std::size_t i = 0; i < ws.planeEdges.size();) {
    std::size_t j = i;
    int net = 0;
    const auto k = key(ws.planeEdges[i]);
    while (j < ws.planeEdges.size() && key(ws.planeEdges[j]) == k) {
      net += ws.planeEdges[j][0] < ws.planeEdges[j][1] ? 1 : -1;
      ++j;
    }
    if (net > 1 || net < -1) throw Error(ErrorCode::InvalidArgument, "cut: the mesh is not manifold along the plane");
    if (net != 0) {
      std::uint32_t lo = std::uint32_t(k >> 32), hi = std::uint32_t(k & 0xffffffffu);
      // The cap runs opposite to the surface boundary.
      if (net > 0) ws.capEdges.push_back({hi, lo});
      else ws.capEdges.push_back({lo, hi});
    }
    i = j;
  }
  if (ws.capEdges.empty()) return out;

  // Chain cap edges into closed loops: sort by start vertex, then follow.
  std::sort(ws.capEdges.begin(), ws.capEdges.end());
  ws.used.assign(ws.capEdges.size(), 0);
  auto findFrom = [&](std::uint32_t v) -> std::size_t {
    auto it = std::lower_bound(ws.capEdges.begin(), ws.capEdges.end(), std::array<std::uint32_t, 2>{v, 0});
    for (; it != ws.capEdges.end() && (*it)[0] == v; ++it)
      if (!ws.used[std::size_t(it - ws.capEdges.begin())]) return std::size_t(it - ws.capEdges.begin());
    return SIZE_MAX;
  };
  std::vector<std::vector<Vec2>> loops2d;
  std::vector<std::vector<std::uint32_t>> loopIds;
  for (std::size_t start = 0; start < ws.capEdges.size(); ++start) {
    if (ws.used[start]) continue;
    std::vector<std::uint32_t> ids;
    std::size_t e = start;
    const std::uint32_t first = ws.capEdges[start][0];
    while (true) {
      ws.used[e] = 1;
      ids.push_back(ws.capEdges[e][0]);
      const std::uint32_t next = ws.capEdges[e][1];
      if (next == first) break;
      e = findFrom(next);
      if (e == SIZE_MAX) throw Error(ErrorCode::InvalidArgument, "cut: the section outline does not close (is the mesh closed?)");
    }
    std::vector<Vec2> pts;
    pts.reserve(ids.size());
    for (auto id : ids) pts.push_back(frame.to2d(out.positions[id]));
    double area = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Vec2 &p = pts[i], &q = pts[(i + 1) % pts.size()];
      area += p.x() * q.y() - q.x() * p.y();
    }
    if (ids.size() < 3) continue;  // a sliver with no area
    stats.holes += area < 0;
    ++stats.loops;
    loops2d.push_back(std::move(pts));
    loopIds.push_back(std::move(ids));
  }
  if (loops2d.empty()) return out;
  geometry::Triangulation2 tri;
  try {
    tri = geometry::triangulateLoops(loops2d);
  } catch (const Error& e) {
    throw Error(ErrorCode::InvalidArgument, std::string("cut: cannot triangulate the cap: ") + e.what());
  }
  std::vector<std::uint32_t> flat;
  for (const auto& ids : loopIds) flat.insert(flat.end(), ids.begin(), ids.end());
  for (const auto& t : tri.triangles) {
    out.triangles.push_back({flat[t[0]], flat[t[1]], flat[t[2]]});
    out.groups.push_back(capGroup);
  }
  stats.capTriangles += tri.triangles.size();
  return out;
}

}  // namespace

struct PlaneCutter::Impl {
  Mesh combined;  // outer + inners, inners oriented by nesting parity; groups per CutGroup
  EdgeTable combinedEdges;
  std::vector<Mesh> inners;  // outward oriented, for fillInner
  std::vector<EdgeTable> innerEdges;
  std::vector<std::uint32_t> innerOfTriangle;
  mutable Workspace ws;
};

PlaneCutter::PlaneCutter(Mesh outer, std::vector<Mesh> inners) : mImpl(std::make_unique<Impl>()) {
  requireClosed(outer, "outer mesh");
  for (std::size_t i = 0; i < inners.size(); ++i) requireClosed(inners[i], "inner mesh " + std::to_string(i + 1));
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

namespace {

Mesh cutSequence(const Mesh& mesh, const EdgeTable& firstEdges, const std::vector<Plane>& planes, CapStats& stats, Workspace& ws) {
  Mesh current = clipAndCap(mesh, firstEdges, planes[0], kGroupCap, stats, ws);
  for (std::size_t p = 1; p < planes.size() && !current.empty(); ++p) {
    EdgeTable et = buildEdgeTable(current);
    current = clipAndCap(current, et, planes[p], kGroupCap + std::uint32_t(p), stats, ws);
  }
  return current;
}

}  // namespace

CutResult PlaneCutter::cut(const std::vector<Plane>& planes, const CutOptions& options) const {
  if (planes.empty() || planes.size() > 3)
    throw Error(ErrorCode::InvalidArgument, "a cut takes 1 to 3 planes, got " + std::to_string(planes.size()));
  CutResult r;
  for (std::size_t p = 0; p < planes.size(); ++p) {
    try {
      r.frames.push_back(planeFrame(planes[p]));
    } catch (const Error& e) {
      throw Error(ErrorCode::InvalidArgument, "plane " + std::to_string(p + 1) + ": " + e.what());
    }
  }
  r.solid = cutSequence(mImpl->combined, mImpl->combinedEdges, planes, r.stats, mImpl->ws);
  if (options.fillInner) {
    for (std::size_t i = 0; i < mImpl->inners.size(); ++i) {
      CapStats ignored;
      Mesh m = cutSequence(mImpl->inners[i], mImpl->innerEdges[i], planes, ignored, mImpl->ws);
      if (m.empty()) continue;
      r.inner.push_back(std::move(m));
      r.innerIndex.push_back(i);
    }
  }
  return r;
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
  Mesh out = clipAndCap(m, buildEdgeTable(m), plane, kGroupCap, stats ? *stats : local, ws);
  return out;
}

}  // namespace cutaway::cut
