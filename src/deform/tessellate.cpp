// Tessellation of a planar region for the 2D deformation (tessellate.h): resampled loops, the
// repository's constrained Delaunay triangulation, then lattice points inserted by Lawson
// flips that never cross a boundary edge.

#include "cutaway/deform/tessellate.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "cutaway/error.h"

namespace cutaway::deform {

namespace {

[[noreturn]] void fail(const std::string& message) { throw Error(ErrorCode::InvalidArgument, message); }

inline double orient(const Vec2& a, const Vec2& b, const Vec2& c) { return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x()); }

inline int next3(int i) { return i == 2 ? 0 : i + 1; }
inline int prev3(int i) { return i == 0 ? 2 : i - 1; }

// d strictly inside the circle through counter-clockwise a, b, c, beyond rounding.
bool inCircle(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double adx = a.x() - d.x(), ady = a.y() - d.y();
  const double bdx = b.x() - d.x(), bdy = b.y() - d.y();
  const double cdx = c.x() - d.x(), cdy = c.y() - d.y();
  const double al = adx * adx + ady * ady, bl = bdx * bdx + bdy * bdy, cl = cdx * cdx + cdy * cdy;
  const double t1 = al * (bdx * cdy - cdx * bdy), t2 = bl * (cdx * ady - adx * cdy), t3 = cl * (adx * bdy - bdx * ady);
  const double scale = al * (std::abs(bdx * cdy) + std::abs(cdx * bdy)) + bl * (std::abs(cdx * ady) + std::abs(adx * cdy)) +
                       cl * (std::abs(adx * bdy) + std::abs(bdx * ady));
  return t1 + t2 + t3 > 1e-12 * scale;
}

// A counter-clockwise triangle; edge i is opposite v[i] (from v[i+1] to v[i+2]); n[i] is the
// face across it, -1 on the boundary (the only constraints: the region's loops).
struct Face {
  int v[3];
  int n[3];
};

class Inserter {
 public:
  Inserter(std::vector<Vec2> points, const std::vector<Tri>& triangles, double edgeLength)
      : mPoints(std::move(points)), mTol(1e-12 * edgeLength * edgeLength) {
    mFaces.resize(triangles.size());
    struct E {
      int a, b, face, edge;
    };
    std::vector<E> edges;
    edges.reserve(3 * triangles.size());
    for (std::size_t f = 0; f < triangles.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        mFaces[f].v[k] = int(triangles[f][k]);
        mFaces[f].n[k] = -1;
      }
    for (std::size_t f = 0; f < triangles.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = mFaces[f].v[next3(k)], b = mFaces[f].v[prev3(k)];
        edges.push_back({std::min(a, b), std::max(a, b), int(f), k});
      }
    std::sort(edges.begin(), edges.end(), [](const E& x, const E& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
    for (std::size_t i = 1; i < edges.size(); ++i)
      if (edges[i].a == edges[i - 1].a && edges[i].b == edges[i - 1].b) {
        mFaces[edges[i].face].n[edges[i].edge] = edges[i - 1].face;
        mFaces[edges[i - 1].face].n[edges[i - 1].edge] = edges[i].face;
      }
  }

  // Inserts p unless it falls outside the triangulation or on a boundary edge.
  void insert(const Vec2& p) {
    int f = -1, edge = -1;
    if (!walk(p, f, edge) && !scan(p, f, edge)) return;
    if (edge >= 0 && mFaces[f].n[edge] < 0) return;  // on the boundary: not an interior point
    const int pi = int(mPoints.size());
    mPoints.push_back(p);
    if (edge < 0)
      splitFace(f, pi);
    else
      splitEdge(f, edge, pi);
    mHint = f;
  }

  const std::vector<Vec2>& points() const { return mPoints; }
  const std::vector<Face>& faces() const { return mFaces; }

 private:
  // Where p is in face f: 1 strictly inside, 0 outside, or on edge `edge` (returns 2).
  int classify(int f, const Vec2& p, int& edge) const {
    const Face& F = mFaces[f];
    int zero = -1;
    for (int k = 0; k < 3; ++k) {
      const double o = orient(mPoints[F.v[next3(k)]], mPoints[F.v[prev3(k)]], p);
      if (o < -mTol) return 0;
      if (o <= mTol) {
        if (zero >= 0) return 0;  // at a vertex: not a new point
        zero = k;
      }
    }
    edge = zero;
    return zero >= 0 ? 2 : 1;
  }

  bool walk(const Vec2& p, int& f, int& edge) const {
    if (mHint < 0) return false;
    int cur = mHint;
    for (std::size_t steps = 0; steps <= mFaces.size(); ++steps) {
      const Face& F = mFaces[cur];
      int out = -1;
      for (int k = 0; k < 3 && out < 0; ++k)
        if (orient(mPoints[F.v[next3(k)]], mPoints[F.v[prev3(k)]], p) < -mTol) out = k;
      if (out < 0) {
        f = cur;
        edge = -1;
        return classify(cur, p, edge) != 0;
      }
      if (F.n[out] < 0) return false;  // the walk left the region: the scan decides
      cur = F.n[out];
    }
    return false;
  }

  bool scan(const Vec2& p, int& f, int& edge) const {
    for (int g = 0; g < int(mFaces.size()); ++g) {
      int e = -1;
      if (classify(g, p, e) != 0) {
        f = g;
        edge = e;
        return true;
      }
    }
    return false;
  }

  void relink(int face, int from, int to) {
    if (face < 0) return;
    Face& F = mFaces[face];
    for (int k = 0; k < 3; ++k)
      if (F.n[k] == from) {
        F.n[k] = to;
        return;
      }
  }

  void splitFace(int f, int p) {
    const Face old = mFaces[f];
    const int a = old.v[0], b = old.v[1], c = old.v[2];
    const int f1 = int(mFaces.size()), f2 = f1 + 1;
    mFaces.push_back({});
    mFaces.push_back({});
    mFaces[f] = Face{{p, b, c}, {old.n[0], f1, f2}};
    mFaces[f1] = Face{{a, p, c}, {f, old.n[1], f2}};
    mFaces[f2] = Face{{a, b, p}, {f, f1, old.n[2]}};
    relink(old.n[1], f, f1);
    relink(old.n[2], f, f2);
    legalize(f, p);
    legalize(f1, p);
    legalize(f2, p);
    flush();
  }

  void splitEdge(int f, int i, int p) {
    const int g = mFaces[f].n[i];
    const Face F = mFaces[f], G = mFaces[g];
    int j = 0;
    while (G.n[j] != f) ++j;
    const int a = F.v[i], x = F.v[next3(i)], y = F.v[prev3(i)], q = G.v[j];
    const int A = F.n[next3(i)], B = F.n[prev3(i)], C = G.n[next3(j)], D = G.n[prev3(j)];
    const int f2 = int(mFaces.size()), g2 = f2 + 1;
    mFaces.push_back({});
    mFaces.push_back({});
    mFaces[f] = Face{{a, x, p}, {g2, f2, B}};
    mFaces[f2] = Face{{a, p, y}, {g, A, f}};
    mFaces[g] = Face{{q, y, p}, {f2, g2, D}};
    mFaces[g2] = Face{{q, p, x}, {f, C, g}};
    relink(A, f, f2);
    relink(C, g, g2);
    legalize(f, p);
    legalize(f2, p);
    legalize(g, p);
    legalize(g2, p);
    flush();
  }

  void legalize(int f, int p) { mStack.push_back({f, p}); }

  // Flips every edge opposite the new point that is not locally Delaunay.
  void flush() {
    while (!mStack.empty()) {
      const auto [f, p] = mStack.back();
      mStack.pop_back();
      Face& F = mFaces[f];
      int i = 0;
      while (i < 3 && F.v[i] != p) ++i;
      if (i == 3) continue;  // flipped away meanwhile
      const int g = F.n[i];
      if (g < 0) continue;  // a boundary edge stays
      const Face G = mFaces[g];
      int j = 0;
      while (G.n[j] != f) ++j;
      const int x = F.v[next3(i)], y = F.v[prev3(i)], q = G.v[j];
      if (!inCircle(mPoints[F.v[0]], mPoints[F.v[1]], mPoints[F.v[2]], mPoints[q])) continue;
      // The quadrilateral p x q y is convex when q is in p's circle across x y; keep it so.
      if (orient(mPoints[p], mPoints[x], mPoints[q]) <= mTol || orient(mPoints[p], mPoints[q], mPoints[y]) <= mTol) continue;
      const int A = F.n[next3(i)], B = F.n[prev3(i)], C = G.n[next3(j)], D = G.n[prev3(j)];
      mFaces[f] = Face{{p, x, q}, {C, g, B}};
      mFaces[g] = Face{{p, q, y}, {D, A, f}};
      relink(C, g, f);
      relink(A, f, g);
      mStack.push_back({f, p});
      mStack.push_back({g, p});
    }
  }

  std::vector<Vec2> mPoints;
  std::vector<Face> mFaces;
  std::vector<std::pair<int, int>> mStack;
  double mTol;
  int mHint = -1;
};

// Boundary edges in buckets of side `cell`, for the clearance test.
struct SegmentGrid {
  Vec2 lo;
  double cell;
  int cols, rows;
  std::vector<int> start, items;
  std::vector<std::pair<Vec2, Vec2>> segments;

  SegmentGrid(std::vector<std::pair<Vec2, Vec2>> segs, const Vec2& boxLo, const Vec2& boxHi, double c) : segments(std::move(segs)) {
    lo = boxLo;
    cell = c;
    cols = std::max(1, int(std::ceil((boxHi.x() - boxLo.x()) / c)) + 1);
    rows = std::max(1, int(std::ceil((boxHi.y() - boxLo.y()) / c)) + 1);
    start.assign(std::size_t(cols) * rows + 1, 0);
    auto each = [&](const std::pair<Vec2, Vec2>& s, auto&& fn) {
      const Vec2 a = s.first.cwiseMin(s.second), b = s.first.cwiseMax(s.second);
      const int c0 = colOf(a.x()), c1 = colOf(b.x()), r0 = rowOf(a.y()), r1 = rowOf(b.y());
      for (int r = r0; r <= r1; ++r)
        for (int cc = c0; cc <= c1; ++cc) fn(std::size_t(r) * cols + cc);
    };
    for (const auto& s : segments) each(s, [&](std::size_t id) { ++start[id + 1]; });
    for (std::size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
    items.resize(start.back());
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int k = 0; k < int(segments.size()); ++k) each(segments[k], [&](std::size_t id) { items[fill[id]++] = k; });
  }
  int colOf(double x) const { return std::clamp(int(std::floor((x - lo.x()) / cell)), 0, cols - 1); }
  int rowOf(double y) const { return std::clamp(int(std::floor((y - lo.y()) / cell)), 0, rows - 1); }

  // Whether some segment is closer to p than r (r <= cell).
  bool near(const Vec2& p, double r) const {
    const int c = colOf(p.x()), w = rowOf(p.y());
    const double r2 = r * r;
    for (int rr = std::max(0, w - 1); rr <= std::min(rows - 1, w + 1); ++rr)
      for (int cc = std::max(0, c - 1); cc <= std::min(cols - 1, c + 1); ++cc) {
        const std::size_t id = std::size_t(rr) * cols + cc;
        for (int k = start[id]; k < start[id + 1]; ++k) {
          const auto& [a, b] = segments[items[k]];
          const Vec2 ab = b - a;
          const double len2 = ab.squaredNorm();
          const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
          if ((a + t * ab - p).squaredNorm() < r2) return true;
        }
      }
    return false;
  }
};

// The loop without consecutive repeats (nor a closing repeat); at least 3 points.
std::vector<Vec2> cleanLoop(const std::vector<Vec2>& loop, std::size_t l) {
  std::vector<Vec2> pts;
  for (const Vec2& p : loop) {
    if (!p.allFinite()) fail("tessellate: loop " + std::to_string(l) + " has a point that is not finite");
    if (pts.empty() || p != pts.back()) pts.push_back(p);
  }
  while (pts.size() > 1 && pts.front() == pts.back()) pts.pop_back();
  if (pts.size() < 3)
    fail("tessellate: loop " + std::to_string(l) + " has " + std::to_string(pts.size()) + " distinct points; at least 3 are needed");
  return pts;
}

// Every vertex kept, edges longer than h split evenly.
std::vector<Vec2> splitLoop(const std::vector<Vec2>& pts, double h, std::size_t maxPoints) {
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec2 a = pts[i], b = pts[(i + 1) % pts.size()];
    const double steps = std::ceil((b - a).norm() / h * (1.0 - 1e-9));
    if (steps + double(out.size()) > double(maxPoints)) fail("tessellate: the mesh would pass " + std::to_string(maxPoints) + " vertices");
    const int k = std::max(1, int(steps));
    for (int j = 0; j < k; ++j) out.push_back(j == 0 ? a : Vec2(a + (b - a) * (double(j) / k)));
  }
  return out;
}

// Even steps of about h along the loop between its corners (turns above 45 degrees over a
// window of h, the sharpest kept where several lie within h / 2).
std::vector<Vec2> resampleLoop(const std::vector<Vec2>& pts, double h, std::size_t maxPoints) {
  const std::size_t n = pts.size();
  std::vector<double> s(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) s[i + 1] = s[i] + (pts[(i + 1) % n] - pts[i]).norm();
  const double perimeter = s[n];
  if (perimeter / h > double(maxPoints)) fail("tessellate: the mesh would pass " + std::to_string(maxPoints) + " vertices");
  if (perimeter < 4 * h) return splitLoop(pts, h, maxPoints);
  auto at = [&](double arc) {
    arc = std::fmod(arc, perimeter);
    if (arc < 0) arc += perimeter;
    const std::size_t i = std::min<std::size_t>(n - 1, std::size_t(std::upper_bound(s.begin(), s.end(), arc) - s.begin()) - 1);
    const double len = s[i + 1] - s[i];
    const double t = len > 0 ? (arc - s[i]) / len : 0.0;
    return Vec2(pts[i] + t * (pts[(i + 1) % n] - pts[i]));
  };
  const double cos45 = std::sqrt(0.5);
  std::vector<std::pair<double, std::size_t>> candidates;  // (cosine of the turn, vertex)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 d1 = pts[i] - at(s[i] - 0.5 * h), d2 = at(s[i] + 0.5 * h) - pts[i];
    const double l1 = d1.norm(), l2 = d2.norm();
    if (!(l1 > 0) || !(l2 > 0)) continue;
    const double c = d1.dot(d2) / (l1 * l2);
    if (c < cos45) candidates.emplace_back(c, i);
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<std::size_t> corners;
  for (const auto& [c, i] : candidates) {
    bool apart = true;
    for (std::size_t k : corners) {
      const double d = std::abs(s[i] - s[k]);
      if (std::min(d, perimeter - d) < 0.5 * h) {
        apart = false;
        break;
      }
    }
    if (apart) corners.push_back(i);
  }
  std::sort(corners.begin(), corners.end());
  std::vector<Vec2> out;
  if (corners.empty()) {
    const int k = std::max(3, int(std::lround(perimeter / h)));
    for (int j = 0; j < k; ++j) out.push_back(at(perimeter * j / k));
    return out;
  }
  for (std::size_t c = 0; c < corners.size(); ++c) {
    const double from = s[corners[c]];
    double len = (c + 1 < corners.size() ? s[corners[c + 1]] : s[corners[0]] + perimeter) - from;
    const int k = std::max(1, int(std::lround(len / h)));
    out.push_back(pts[corners[c]]);
    for (int j = 1; j < k; ++j) out.push_back(at(from + len * j / k));
  }
  if (out.size() < 3) return splitLoop(pts, h, maxPoints);
  return out;
}

}  // namespace

Mesh2 tessellateLoops(const std::vector<std::vector<Vec2>>& loops, const TessellationOptions& options) {
  const double h = options.edgeLength;
  if (!(h > 0) || !std::isfinite(h)) fail("tessellate: edgeLength must be > 0 and finite, got " + std::to_string(h));
  if (!(options.clearance >= 0.25 && options.clearance <= 1.0))
    fail("tessellate: clearance must be in [0.25, 1], got " + std::to_string(options.clearance));
  if (loops.empty()) fail("tessellate: no loops");

  std::vector<std::vector<Vec2>> clean;
  clean.reserve(loops.size());
  Vec2 lo = Vec2::Constant(INFINITY), hi = Vec2::Constant(-INFINITY);
  for (std::size_t l = 0; l < loops.size(); ++l) {
    clean.push_back(cleanLoop(loops[l], l));
    for (const Vec2& p : clean.back()) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  auto boundary = [&](bool resample) {
    std::vector<std::vector<Vec2>> out;
    std::size_t total = 0;
    for (const auto& pts : clean) {
      out.push_back(resample ? resampleLoop(pts, h, options.maxVertices) : splitLoop(pts, h, options.maxVertices));
      total += out.back().size();
      if (total > options.maxVertices) fail("tessellate: the mesh would pass " + std::to_string(options.maxVertices) + " vertices");
    }
    return out;
  };
  // Resampled loops may cross where the region is thinner than an edge: then as given.
  std::vector<std::vector<Vec2>> sampled = boundary(options.resampleBoundary);
  geometry::Triangulation2 cdt;
  try {
    cdt = geometry::triangulateLoops(sampled);
  } catch (const Error& e) {
    if (!options.resampleBoundary || e.code() != ErrorCode::InvalidArgument) throw;
    sampled = boundary(false);
    cdt = geometry::triangulateLoops(sampled);
  }
  std::size_t boundaryPoints = 0;
  for (const auto& loop : sampled) boundaryPoints += loop.size();

  // The lattice: rows dy apart, every other row shifted half a spacing, centered in the box.
  const double dy = h * std::sqrt(3.0) / 2.0;
  const Vec2 size = hi - lo;
  const double rowsD = std::floor(size.y() / dy) + 1, colsD = std::floor(size.x() / h) + 1;
  if (rowsD * colsD > double(options.maxVertices))
    fail("tessellate: the mesh would pass " + std::to_string(options.maxVertices) + " vertices (edgeLength " + std::to_string(h) + ")");
  const int rows = int(rowsD), cols = int(colsD);
  const double y0 = lo.y() + 0.5 * (size.y() - (rows - 1) * dy);
  const double x0 = lo.x() + 0.5 * (size.x() - (cols - 1) * h) - 0.25 * h;

  std::vector<std::pair<Vec2, Vec2>> segments;
  segments.reserve(boundaryPoints);
  for (const auto& loop : sampled)
    for (std::size_t i = 0; i < loop.size(); ++i) segments.emplace_back(loop[i], loop[(i + 1) % loop.size()]);
  const double clear = options.clearance * h;
  const SegmentGrid grid(segments, lo, hi, h);

  Inserter inserter(cdt.vertices, cdt.triangles, h);
  std::vector<double> crossings;
  std::vector<Vec2> rowPoints;
  for (int r = 0; r < rows; ++r) {
    const double y = y0 + r * dy;
    // Even-odd inside test along the row: crossings of the loops' edges (half-open in y).
    crossings.clear();
    for (const auto& [a, b] : segments)
      if ((a.y() <= y) != (b.y() <= y)) crossings.push_back(a.x() + (y - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
    std::sort(crossings.begin(), crossings.end());
    rowPoints.clear();
    const double shift = (r % 2) ? 0.5 * h : 0.0;
    std::size_t passed = 0;
    for (int c = 0; c <= cols; ++c) {
      const Vec2 p(x0 + c * h + shift, y);
      while (passed < crossings.size() && crossings[passed] < p.x()) ++passed;
      if (passed % 2 == 0) continue;
      if (grid.near(p, clear)) continue;
      rowPoints.push_back(p);
    }
    // Alternate directions so that each point is inserted next to the previous one.
    if (r % 2) std::reverse(rowPoints.begin(), rowPoints.end());
    for (const Vec2& p : rowPoints) inserter.insert(p);
  }

  // The mesh, without the vertices the triangulation merged away.
  const auto& points = inserter.points();
  std::vector<int> remap(points.size(), -1);
  Mesh2 mesh;
  mesh.triangles.reserve(inserter.faces().size());
  for (const Face& f : inserter.faces()) {
    std::array<int, 3> t;
    for (int k = 0; k < 3; ++k) {
      int& m = remap[f.v[k]];
      if (m < 0) {
        m = int(mesh.vertices.size());
        mesh.vertices.push_back(points[f.v[k]]);
      }
      t[k] = m;
    }
    mesh.triangles.push_back(t);
  }
  return mesh;
}

Mesh2 tessellatePolygon(const geometry::PolygonWithHoles& polygon, const TessellationOptions& options) {
  std::vector<std::vector<Vec2>> loops;
  loops.reserve(1 + polygon.holes.size());
  loops.push_back(polygon.outer);
  for (const auto& h : polygon.holes) loops.push_back(h);
  return tessellateLoops(loops, options);
}

Mesh2 tessellateRectangle(const Vec2& lo, const Vec2& hi, const TessellationOptions& options) {
  if (!lo.allFinite() || !hi.allFinite() || !(hi.x() > lo.x()) || !(hi.y() > lo.y()))
    fail("tessellate: rectangle corners (" + std::to_string(lo.x()) + ", " + std::to_string(lo.y()) + ") to (" + std::to_string(hi.x()) + ", " +
         std::to_string(hi.y()) + ") are not finite or hi is not above lo");
  return tessellateLoops({{lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())}}, options);
}

}  // namespace cutaway::deform
