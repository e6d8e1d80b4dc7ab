#include "cutaway/geometry/triangulate.h"

// Our own constrained Delaunay triangulation on CGAL's exact predicates, not CGAL's CDT: CGAL's
// insert_constraint builds a std::stack per constraint and std::lists per missing edge, and its
// containers free their blocks on clear(), so a cut there allocated ~2,800 times; a plane drag
// wants none. Incremental Lawson insertion (BRIO order), Sloan's edge recovery by flips, then
// Lawson flips of the recovered region back to constrained Delaunay.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "cutaway/error.h"

namespace cutaway::geometry {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_2;
constexpr std::uint32_t kNone = UINT32_MAX;
constexpr std::uint32_t kSuper = 3;  // vertices 0..2 are the enclosing triangle's corners

inline int next3(int i) { return i == 2 ? 0 : i + 1; }
inline int prev3(int i) { return i == 0 ? 2 : i - 1; }

// A counter-clockwise triangle; edge i is opposite v[i] and runs v[i+1] -> v[i+2]; n[i] is the
// face across edge i (kNone on the enclosing triangle's boundary).
struct Face {
  std::uint32_t v[3];
  std::uint32_t n[3];
  std::uint8_t fixed;  // bit i: edge i is a constraint
  int vindex(std::uint32_t x) const { return v[0] == x ? 0 : (v[1] == x ? 1 : 2); }
  int nindex(std::uint32_t f) const { return n[0] == f ? 0 : (n[1] == f ? 1 : 2); }
};

// Distance along a Hilbert curve over a 65536 x 65536 grid: neighbors on the curve are
// neighbors in the plane, which keeps the point-location walks short.
std::uint64_t hilbertKey(std::uint32_t x, std::uint32_t y) {
  std::uint64_t d = 0;
  for (std::uint32_t s = 1u << 15; s > 0; s >>= 1) {
    const std::uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
    d += std::uint64_t(s) * s * ((3 * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        x = 0xFFFFu - x;
        y = 0xFFFFu - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

struct Edge2 {
  std::uint32_t a, b;
};

}  // namespace

struct LoopTriangulator::Impl {
  std::vector<Point> pts;            // kSuper corners, then the distinct input points
  std::vector<std::uint32_t> vface;  // a face incident to each vertex
  std::vector<std::uint32_t> vertexOf;    // input index -> vertex
  std::vector<std::uint32_t> firstInput;  // vertex -> first input index with that point
  std::vector<Face> faces;
  std::vector<std::uint32_t> work;                          // legalization stack
  std::vector<std::pair<std::uint64_t, std::uint32_t>> order;  // insertion order (key, input)
  std::vector<Edge2> ring, fresh;                            // edge recovery
  std::vector<int> depth;
  std::vector<std::uint32_t> level, deeper;
  std::uint32_t rng = 0;

  std::uint32_t random() {  // xorshift32: deterministic, so replays give the same triangles
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return rng;
  }
  int orient(std::uint32_t a, std::uint32_t b, std::uint32_t c) const { return int(CGAL::orientation(pts[a], pts[b], pts[c])); }
  int orient(std::uint32_t a, std::uint32_t b, const Point& c) const { return int(CGAL::orientation(pts[a], pts[b], c)); }
  // d strictly inside the circumcircle of face f.
  bool inCircle(const Face& f, std::uint32_t d) const {
    return CGAL::side_of_oriented_circle(pts[f.v[0]], pts[f.v[1]], pts[f.v[2]], pts[d]) == CGAL::ON_POSITIVE_SIDE;
  }

  void relink(std::uint32_t g, std::uint32_t from, std::uint32_t to) {
    if (g == kNone) return;
    Face& G = faces[g];
    G.n[G.nindex(from)] = to;
  }
  void set(std::uint32_t f, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t na, std::uint32_t nb, std::uint32_t nc,
           std::uint8_t fixed) {
    faces[f] = Face{{a, b, c}, {na, nb, nc}, fixed};
  }
  static std::uint8_t bit(const Face& f, int i) { return std::uint8_t((f.fixed >> i) & 1); }

  // Flips edge i of face t (must be a strictly convex quad). Afterwards t = (p, q, d) and
  // u = (p, d, r), where p = t.v[i] and d is the vertex across; the new edge is t's edge 1.
  void flip(std::uint32_t t, int i) {
    const Face T = faces[t];
    const std::uint32_t u = T.n[i];
    const Face U = faces[u];
    const int j = U.nindex(t);
    const std::uint32_t p = T.v[i], q = T.v[next3(i)], r = T.v[prev3(i)], d = U.v[j];
    const std::uint32_t tq = T.n[next3(i)], tr = T.n[prev3(i)], ur = U.n[next3(j)], uq = U.n[prev3(j)];
    set(t, p, q, d, ur, u, tr, std::uint8_t(bit(U, next3(j)) | bit(T, prev3(i)) << 2));
    set(u, p, d, r, uq, tq, t, std::uint8_t(bit(U, prev3(j)) | bit(T, next3(i)) << 1));
    relink(ur, u, t);
    relink(tq, t, u);
    vface[p] = vface[q] = vface[d] = t;
    vface[r] = u;
  }

  // Walks from face f to the face containing point x. Returns the face; `zeros` gets a bit per
  // edge that x lies on.
  std::uint32_t locate(const Point& x, std::uint32_t f, int& zeros) {
    for (std::size_t steps = 0;; ++steps) {
      if (steps > 4 * faces.size() + 64) throw Error(ErrorCode::Internal, "triangulate: point location did not terminate");
      const Face& F = faces[f];
      const int start = int(random() % 3);
      bool moved = false;
      zeros = 0;
      for (int k = 0; k < 3; ++k) {
        const int i = (start + k) % 3;
        const int o = orient(F.v[next3(i)], F.v[prev3(i)], x);
        if (o < 0) {
          f = F.n[i];
          moved = true;
          break;
        }
        if (o == 0) zeros |= 1 << i;
      }
      if (!moved) return f;
    }
  }

  // Restores the Delaunay property around a new vertex p after a split.
  void legalizeAround(std::uint32_t p) {
    while (!work.empty()) {
      const std::uint32_t f = work.back();
      work.pop_back();
      const Face& F = faces[f];
      const int i = F.vindex(p);
      const std::uint32_t g = F.n[i];
      if (g == kNone || bit(F, i)) continue;
      if (!inCircle(F, faces[g].v[faces[g].nindex(f)])) continue;
      flip(f, i);
      work.push_back(f);
      work.push_back(g);
    }
  }

  // Inserts vertex p (already in pts), starting the search at face `hint`. Returns the vertex
  // the point landed on when it repeats one, else p.
  std::uint32_t insert(std::uint32_t p, std::uint32_t hint) {
    int zeros = 0;
    const std::uint32_t t = locate(pts[p], hint, zeros);
    const Face T = faces[t];
    if (zeros == 3 || (zeros & (zeros - 1))) {  // on two edges: at their shared vertex
      for (int i = 0; i < 3; ++i)
        if (!(zeros & (1 << i))) return T.v[i];
    }
    work.clear();
    if (zeros == 0) {
      const std::uint32_t a = T.v[0], b = T.v[1], c = T.v[2], na = T.n[0], nb = T.n[1], nc = T.n[2];
      const auto f1 = std::uint32_t(faces.size()), f2 = f1 + 1;
      faces.resize(faces.size() + 2);
      set(t, a, b, p, f1, f2, nc, std::uint8_t(bit(T, 2) << 2));
      set(f1, b, c, p, f2, t, na, std::uint8_t(bit(T, 0) << 2));
      set(f2, c, a, p, t, f1, nb, std::uint8_t(bit(T, 1) << 2));
      relink(na, t, f1);
      relink(nb, t, f2);
      vface[a] = vface[b] = vface[p] = t;
      vface[c] = f1;
      work.insert(work.end(), {t, f1, f2});
    } else {
      const int i = zeros == 1 ? 0 : (zeros == 2 ? 1 : 2);
      const std::uint32_t u = T.n[i];
      if (u == kNone) throw Error(ErrorCode::Internal, "triangulate: a point fell on the enclosing triangle");
      const Face U = faces[u];
      const int j = U.nindex(t);
      const std::uint32_t x = T.v[i], y = T.v[next3(i)], z = T.v[prev3(i)], w = U.v[j];
      const std::uint32_t t1 = T.n[next3(i)], t2 = T.n[prev3(i)], u1 = U.n[next3(j)], u2 = U.n[prev3(j)];
      const auto b = std::uint32_t(faces.size()), d = b + 1;
      faces.resize(faces.size() + 2);
      // The split edge carries its constraint bit onto both halves.
      const std::uint8_t e = bit(T, i);
      set(t, x, y, p, d, b, t2, std::uint8_t(e | bit(T, prev3(i)) << 2));
      set(b, x, p, z, u, t1, t, std::uint8_t(e | bit(T, next3(i)) << 1));
      set(u, w, z, p, b, d, u2, std::uint8_t(e | bit(U, prev3(j)) << 2));
      set(d, w, p, y, t, u1, u, std::uint8_t(e | bit(U, next3(j)) << 1));
      relink(t1, t, b);
      relink(u1, u, d);
      vface[x] = vface[y] = vface[p] = t;
      vface[z] = b;
      vface[w] = u;
      work.insert(work.end(), {t, b, u, d});
    }
    legalizeAround(p);
    return p;
  }

  // Finds the edge a-b from a's star (a must not be an enclosing corner).
  bool findEdge(std::uint32_t a, std::uint32_t b, std::uint32_t& f, int& i) const {
    const std::uint32_t start = vface[a];
    std::uint32_t g = start;
    do {
      const Face& G = faces[g];
      const int k = G.vindex(a);
      if (G.v[next3(k)] == b) {
        f = g, i = prev3(k);
        return true;
      }
      if (G.v[prev3(k)] == b) {
        f = g, i = next3(k);
        return true;
      }
      g = G.n[next3(k)];
    } while (g != start && g != kNone);
    return false;
  }
  bool findAnyEdge(std::uint32_t a, std::uint32_t b, std::uint32_t& f, int& i) const {
    return a >= kSuper ? findEdge(a, b, f, i) : findEdge(b, a, f, i);
  }
  // A loop edge already constrained is an overlap (two loops along one edge would also break
  // the even-odd count).
  void fix(std::uint32_t f, int i) {
    Face& F = faces[f];
    if (bit(F, i)) crossing();
    F.fixed |= std::uint8_t(1 << i);
    Face& G = faces[F.n[i]];
    G.fixed |= std::uint8_t(1 << G.nindex(f));
  }
  [[noreturn]] static void crossing() {
    throw Error(ErrorCode::InvalidArgument, "triangulate: loop edges cross or overlap; loops must be simple and disjoint");
  }

  // Makes a-c an edge by flipping the edges in `ring` (all the edges it crosses), then flips
  // the new edges back to Delaunay (Sloan 1993). No vertex lies on a-c between its ends.
  void recover(std::uint32_t a, std::uint32_t c) {
    std::size_t head = 0, count = ring.size();
    const std::size_t cap = ring.size();
    fresh.clear();
    std::size_t stall = 0;
    while (count > 0) {
      const Edge2 e = ring[head];
      head = (head + 1) % cap;
      --count;
      std::uint32_t f;
      int i;
      if (!findAnyEdge(e.a, e.b, f, i)) throw Error(ErrorCode::Internal, "triangulate: lost an edge during recovery");
      const Face& F = faces[f];
      const std::uint32_t p = F.v[i], q = F.v[next3(i)], r = F.v[prev3(i)];
      const Face& G = faces[F.n[i]];
      const std::uint32_t d = G.v[G.nindex(f)];
      if (!(orient(p, d, q) < 0 && orient(p, d, r) > 0)) {  // not strictly convex: later
        ring[(head + count) % cap] = e;
        ++count;
        if (++stall > 4 * cap * cap + 16) throw Error(ErrorCode::Internal, "triangulate: edge recovery did not terminate");
        continue;
      }
      flip(f, i);
      const int op = orient(a, c, p), od = orient(a, c, d);
      if ((op < 0 && od > 0) || (op > 0 && od < 0)) {
        ring[(head + count) % cap] = Edge2{p, d};
        ++count;
      } else {
        fresh.push_back(Edge2{p, d});
      }
    }
    std::uint32_t f;
    int i;
    if (!findEdge(a, c, f, i)) throw Error(ErrorCode::Internal, "triangulate: edge recovery failed");
    fix(f, i);
    for (bool flipped = true; flipped;) {
      flipped = false;
      for (Edge2& e : fresh) {
        if (!findAnyEdge(e.a, e.b, f, i)) throw Error(ErrorCode::Internal, "triangulate: lost an edge after recovery");
        const Face& F = faces[f];
        if (bit(F, i)) continue;
        const Face& G = faces[F.n[i]];
        const std::uint32_t d = G.v[G.nindex(f)];
        if (!inCircle(F, d)) continue;
        const std::uint32_t p = F.v[i];
        flip(f, i);
        e = Edge2{p, d};
        flipped = true;
      }
    }
  }

  // Makes a-b a constraint: split at vertices lying on it, each piece recovered by flips.
  void constrain(std::uint32_t a, std::uint32_t b) {
    while (a != b) {
      std::uint32_t f;
      int i;
      if (findEdge(a, b, f, i)) {
        fix(f, i);
        return;
      }
      // The face around a whose far edge the segment crosses, or a vertex on the segment.
      const double bx = pts[b].x() - pts[a].x(), by = pts[b].y() - pts[a].y();
      const std::uint32_t start = vface[a];
      std::uint32_t g = start, through = kNone;
      int k = -1;
      do {
        const Face& G = faces[g];
        const int ka = G.vindex(a);
        const std::uint32_t q = G.v[next3(ka)], r = G.v[prev3(ka)];
        const int oq = orient(a, b, q);
        if (oq == 0 && (pts[q].x() - pts[a].x()) * bx + (pts[q].y() - pts[a].y()) * by > 0) {
          through = q;
          break;
        }
        if (oq < 0 && orient(a, b, r) > 0) {
          k = ka;
          break;
        }
        g = G.n[next3(ka)];
      } while (g != start);
      if (through != kNone) {  // a-through is an edge already
        if (!findEdge(a, through, f, i)) throw Error(ErrorCode::Internal, "triangulate: star walk failed");
        fix(f, i);
        a = through;
        continue;
      }
      if (k < 0) throw Error(ErrorCode::Internal, "triangulate: no face around a vertex faces the constraint");
      // Walk along a-b collecting the crossed edges (q right of the line, r left).
      ring.clear();
      std::uint32_t q = faces[g].v[next3(k)], r = faces[g].v[prev3(k)], end = kNone;
      while (true) {
        const Face& G = faces[g];
        if (bit(G, k)) crossing();
        ring.push_back(Edge2{q, r});
        const std::uint32_t h = G.n[k];
        const Face& H = faces[h];
        const int m = H.nindex(g);
        const std::uint32_t s = H.v[m];
        if (s == b) {
          end = b;
          break;
        }
        const int os = orient(a, b, s);
        if (os == 0) {
          end = s;
          break;
        }
        if (os < 0) {
          q = s;
          k = prev3(m);
        } else {
          r = s;
          k = next3(m);
        }
        g = h;
      }
      recover(a, end);
      a = end;
    }
  }

  struct Bounds {
    Vec2 lo, hi;
  };

  // The triangulation of the loops, as a list of steps.
  void run(std::span<const Vec2> points, std::span<const std::uint32_t> loopSizes, std::vector<Tri>& out) {
    out.clear();
    const std::size_t total = checkLoops(points, loopSizes);
    if (total == 0) return;
    const Bounds box = checkedBounds(points, loopSizes);
    startEnclosingTriangle(box, total);
    insertionOrder(points, box);
    insertPoints(points);
    constrainLoops(loopSizes);
    nestingDepths();
    emitInside(out);
  }

  // Every loop has 3 points or more and the sizes add up to the points; returns their number.
  static std::size_t checkLoops(std::span<const Vec2> points, std::span<const std::uint32_t> loopSizes) {
    std::size_t total = 0;
    for (std::size_t l = 0; l < loopSizes.size(); ++l) {
      if (loopSizes[l] < 3)
        throw Error(ErrorCode::InvalidArgument, "triangulate: loop " + std::to_string(l) + " has " + std::to_string(loopSizes[l]) +
                                                    " points; at least 3 are needed");
      total += loopSizes[l];
    }
    if (total != points.size())
      throw Error(ErrorCode::InvalidArgument, "triangulate: the loop sizes add up to " + std::to_string(total) + " points, but " +
                                                  std::to_string(points.size()) + " were given");
    return total;
  }

  // The points' bounds; throws naming the first point that is not finite.
  static Bounds checkedBounds(std::span<const Vec2> points, std::span<const std::uint32_t> loopSizes) {
    Bounds box{points[0], points[0]};
    std::size_t l = 0, inLoop = 0;
    for (std::size_t i = 0; i < points.size(); ++i, ++inLoop) {
      while (inLoop == loopSizes[l]) ++l, inLoop = 0;
      if (!points[i].allFinite())
        throw Error(ErrorCode::InvalidArgument, "triangulate: loop " + std::to_string(l) + " point " + std::to_string(inLoop) +
                                                    " is not finite");
      box.lo = box.lo.cwiseMin(points[i]);
      box.hi = box.hi.cwiseMax(points[i]);
    }
    return box;
  }

  // An enclosing triangle far outside the points; its corners never reach the output, and the
  // loops' constraints hide them from every triangle inside.
  void startEnclosingTriangle(const Bounds& box, std::size_t total) {
    const Vec2 c = 0.5 * (box.lo + box.hi);
    double radius = 0.5 * (box.hi - box.lo).maxCoeff();
    if (!(radius > 0)) radius = 1;
    radius *= 32;
    if (!std::isfinite(radius) || !std::isfinite(c.x() + 2 * radius) || !std::isfinite(c.y() + 2 * radius))
      throw Error(ErrorCode::InvalidArgument, "triangulate: coordinates too large (magnitudes above about 1e306)");
    pts.clear();
    pts.emplace_back(c.x(), c.y() + 2 * radius);
    pts.emplace_back(c.x() - std::sqrt(3.0) * radius, c.y() - radius);
    pts.emplace_back(c.x() + std::sqrt(3.0) * radius, c.y() - radius);
    faces.clear();
    faces.push_back(Face{{0, 1, 2}, {kNone, kNone, kNone}, 0});
    vface.assign(kSuper, 0);
    vertexOf.assign(total, kNone);
    firstInput.assign(kSuper, kNone);
    faces.reserve(2 * total + 1);
    pts.reserve(total + kSuper);
  }

  // Biased randomized insertion order (Amenta, Choi, Rote): random rounds of doubling size,
  // each sorted along a Hilbert curve, so walks stay short and nearly cocircular loops (a
  // polygonal circle) do not make every insertion flip half the triangulation.
  void insertionOrder(std::span<const Vec2> points, const Bounds& box) {
    const std::size_t total = points.size();
    rng = 0x9E3779B9u;
    order.resize(total);
    const Vec2 span = (box.hi - box.lo).cwiseMax(Vec2::Constant(1e-300));
    for (std::size_t i = 0; i < total; ++i) {
      const Vec2 t = (points[i] - box.lo).cwiseQuotient(span);
      const auto x = std::uint32_t(std::clamp(t.x(), 0.0, 1.0) * 65535.0), y = std::uint32_t(std::clamp(t.y(), 0.0, 1.0) * 65535.0);
      order[i] = {hilbertKey(x, y), std::uint32_t(i)};
    }
    for (std::size_t i = total; i > 1; --i) std::swap(order[i - 1], order[random() % i]);
    for (std::size_t end = total; end > 0;) {
      const std::size_t begin = end / 2 < 16 ? 0 : end / 2;
      std::sort(order.begin() + std::ptrdiff_t(begin), order.begin() + std::ptrdiff_t(end));
      end = begin;
    }
  }

  // Delaunay insertion in that order; an exactly repeated point keeps the earlier vertex.
  void insertPoints(std::span<const Vec2> points) {
    std::uint32_t hint = 0;
    for (const auto& [key, input] : order) {
      const auto v = std::uint32_t(pts.size());
      pts.emplace_back(points[input].x(), points[input].y());
      vface.push_back(0);
      const std::uint32_t landed = insert(v, hint);
      if (landed != v) {
        pts.pop_back();
        vface.pop_back();
        vertexOf[input] = landed;
        if (firstInput[landed] > input) firstInput[landed] = input;
        continue;
      }
      vertexOf[input] = v;
      firstInput.push_back(input);
      hint = vface[v];
    }
  }

  // Every loop edge becomes an edge of the triangulation.
  void constrainLoops(std::span<const std::uint32_t> loopSizes) {
    std::size_t base = 0;
    for (const std::uint32_t n : loopSizes) {
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t a = vertexOf[base + i], b = vertexOf[base + (i + 1) % n];
        if (a != b) constrain(a, b);
      }
      base += n;
    }
  }

  // Nesting depth by flood fill from the enclosing triangle's corner: crossing a constraint
  // adds one; one depth level is filled completely before the next.
  void nestingDepths() {
    depth.assign(faces.size(), -1);
    level.clear();
    level.push_back(vface[0]);
    depth[vface[0]] = 0;
    for (int d = 0; !level.empty(); ++d) {
      deeper.clear();
      while (!level.empty()) {
        const std::uint32_t g = level.back();
        level.pop_back();
        const Face& G = faces[g];
        for (int i = 0; i < 3; ++i) {
          const std::uint32_t n = G.n[i];
          if (n == kNone || depth[n] != -1) continue;
          if (bit(G, i)) {
            deeper.push_back(n);
          } else {
            depth[n] = d;
            level.push_back(n);
          }
        }
      }
      for (const std::uint32_t n : deeper)
        if (depth[n] == -1) {
          depth[n] = d + 1;
          level.push_back(n);
        }
    }
  }

  // The faces at odd depth (the even-odd rule), in input point indices.
  void emitInside(std::vector<Tri>& out) const {
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const Face& F = faces[f];
      if (depth[f] % 2 != 1 || F.v[0] < kSuper || F.v[1] < kSuper || F.v[2] < kSuper) continue;
      out.push_back({firstInput[F.v[0]], firstInput[F.v[1]], firstInput[F.v[2]]});
    }
  }
};

LoopTriangulator::LoopTriangulator() : mImpl(std::make_unique<Impl>()) {}
LoopTriangulator::~LoopTriangulator() = default;
LoopTriangulator::LoopTriangulator(LoopTriangulator&&) noexcept = default;
LoopTriangulator& LoopTriangulator::operator=(LoopTriangulator&&) noexcept = default;

void LoopTriangulator::triangulate(std::span<const Vec2> points, std::span<const std::uint32_t> loopSizes, std::vector<Tri>& triangles) {
  try {
    mImpl->run(points, loopSizes, triangles);
  } catch (...) {
    triangles.clear();
    throw;
  }
}

double Triangulation2::area() const {
  double a = 0;
  for (const auto& t : triangles) {
    const Vec2 &p = vertices[t[0]], &q = vertices[t[1]], &r = vertices[t[2]];
    a += 0.5 * ((q - p).x() * (r - p).y() - (q - p).y() * (r - p).x());
  }
  return a;
}

Triangulation2 triangulateLoops(const std::vector<std::vector<Vec2>>& loops) {
  Triangulation2 out;
  std::vector<std::uint32_t> sizes;
  for (const auto& loop : loops) {
    sizes.push_back(std::uint32_t(loop.size()));
    out.vertices.insert(out.vertices.end(), loop.begin(), loop.end());
  }
  LoopTriangulator().triangulate(out.vertices, sizes, out.triangles);
  return out;
}

Triangulation2 triangulatePolygon(const PolygonWithHoles& polygon) {
  std::vector<std::vector<Vec2>> loops;
  loops.reserve(polygon.holes.size() + 1);
  loops.push_back(polygon.outer);
  loops.insert(loops.end(), polygon.holes.begin(), polygon.holes.end());
  return triangulateLoops(loops);
}

}  // namespace cutaway::geometry
