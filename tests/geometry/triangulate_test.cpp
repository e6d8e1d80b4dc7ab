#include "cutaway/geometry/triangulate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "cutaway/error.h"

using namespace cutaway;
using namespace cutaway::geometry;

namespace {
std::vector<Vec2> square(double cx, double cy, double half, bool ccw = true) {
  std::vector<Vec2> s = {{cx - half, cy - half}, {cx + half, cy - half}, {cx + half, cy + half}, {cx - half, cy + half}};
  if (!ccw) std::reverse(s.begin(), s.end());
  return s;
}
std::vector<Vec2> circle(double cx, double cy, double r, int n) {
  std::vector<Vec2> c;
  for (int i = 0; i < n; ++i) c.emplace_back(cx + r * std::cos(2 * M_PI * i / n), cy + r * std::sin(2 * M_PI * i / n));
  return c;
}
double polygonArea(const std::vector<Vec2>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 &u = p[i], &v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return std::abs(0.5 * a);
}
}  // namespace

TEST(Triangulate, PolygonWithTwoHolesHasExactArea) {
  PolygonWithHoles poly;
  poly.outer = square(0, 0, 5);                       // 100
  poly.holes.push_back(square(-2.5, 0, 1, false));    // 4
  poly.holes.push_back(circle(2.5, 0, 1.5, 40));      // polygonal circle
  Triangulation2 t = triangulatePolygon(poly);
  const double expected = 100.0 - 4.0 - polygonArea(poly.holes[1]);
  EXPECT_NEAR(t.area(), expected, 1e-9);
  // No Steiner points: every vertex is an input vertex, and all triangles are CCW.
  EXPECT_EQ(t.vertices.size(), 4u + 4u + 40u);
  for (const auto& tri : t.triangles) {
    const Vec2 &a = t.vertices[tri[0]], &b = t.vertices[tri[1]], &c = t.vertices[tri[2]];
    EXPECT_GT((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x(), 0);
  }
  // Euler: a polygon with h holes and n vertices triangulates into n + 2h - 2 triangles.
  EXPECT_EQ(t.triangles.size(), 48u + 2 * 2 - 2);
}

TEST(Triangulate, IslandInsideAHoleIsFilled) {
  std::vector<std::vector<Vec2>> loops = {square(0, 0, 4), square(0, 0, 3), square(0, 0, 1)};
  Triangulation2 t = triangulateLoops(loops);
  EXPECT_NEAR(t.area(), 64.0 - 36.0 + 4.0, 1e-12);
}

TEST(Triangulate, ConcavePolygon) {
  std::vector<Vec2> l = {{0, 0}, {4, 0}, {4, 4}, {2, 1}, {0, 4}};
  Triangulation2 t = triangulateLoops({l});
  EXPECT_NEAR(t.area(), polygonArea(l), 1e-12);
  EXPECT_EQ(t.triangles.size(), 3u);
}

TEST(Triangulate, CrossingLoopsAreRejected) {
  EXPECT_THROW(triangulateLoops({square(0, 0, 1), square(1, 0, 1)}), Error);
  std::vector<Vec2> bowtie = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  EXPECT_THROW(triangulateLoops({bowtie}), Error);
}

TEST(Triangulate, BadLoopsAreRejected) {
  EXPECT_THROW(triangulateLoops({{{0, 0}, {1, 0}}}), Error);
  EXPECT_THROW(triangulateLoops({{{0, 0}, {1, 0}, {0, std::nan("")}}}), Error);
}

// ---------------------------------------------------------------- against CGAL's own CDT

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <map>
#include <random>

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, CGAL::Triangulation_face_base_with_info_2<int, K>>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, CGAL::Triangulation_data_structure_2<Vb, Fb>, CGAL::No_constraint_intersection_tag>;

// The reference: CGAL's constrained Delaunay triangulation, faces kept by the even-odd rule.
std::set<std::array<std::uint32_t, 3>> cgalTriangles(const std::vector<std::vector<Vec2>>& loops) {
  Cdt cdt;
  std::uint32_t index = 0;
  for (const auto& loop : loops) {
    std::vector<Cdt::Vertex_handle> vs;
    for (const auto& p : loop) {
      vs.push_back(cdt.insert(K::Point_2(p.x(), p.y())));
      vs.back()->info() = index++;
    }
    for (std::size_t i = 0; i < vs.size(); ++i)
      if (vs[i] != vs[(i + 1) % vs.size()]) cdt.insert_constraint(vs[i], vs[(i + 1) % vs.size()]);
  }
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = -1;
  std::vector<std::pair<Cdt::Face_handle, int>> todo{{cdt.infinite_face(), 0}};
  // Depth by repeated relaxation: a face's depth is the fewest constraints crossed from outside.
  for (bool changed = true; changed;) {
    changed = false;
    for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) {
      if (cdt.is_infinite(f)) {
        if (f->info() != 0) f->info() = 0, changed = true;
        continue;
      }
      for (int i = 0; i < 3; ++i) {
        auto n = f->neighbor(i);
        if (n->info() < 0) continue;
        const int d = n->info() + (cdt.is_constrained(Cdt::Edge(f, i)) ? 1 : 0);
        if (f->info() < 0 || d < f->info()) f->info() = d, changed = true;
      }
    }
  }
  std::set<std::array<std::uint32_t, 3>> out;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info() % 2 != 1) continue;
    std::array<std::uint32_t, 3> t{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    out.insert(t);
  }
  return out;
}

std::set<std::array<std::uint32_t, 3>> canonical(const std::vector<Tri>& tris) {
  std::set<std::array<std::uint32_t, 3>> out;
  for (auto t : tris) {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    out.insert(t);
  }
  return out;
}

// A star-shaped loop with random radii around (cx, cy), counter-clockwise or not.
std::vector<Vec2> randomStar(std::mt19937& rng, double cx, double cy, double r, int n, bool ccw, double minRadius = 0.6) {
  std::uniform_real_distribution<double> jitter(minRadius, 1.0), phase(-0.3, 0.3);
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * (i + phase(rng)) / n, s = r * jitter(rng);
    p.emplace_back(cx + s * std::cos(a), cy + s * std::sin(a));
  }
  if (!ccw) std::reverse(p.begin(), p.end());
  return p;
}

// Random loop sets: an outer star with up to 4 star holes, one holding an island. Sizes keep
// them disjoint: the outer loop stays beyond radius 8.3, holes within 2 of their centers 6
// apart, the island within 0.5 inside a hole that reaches at least 1.1.
std::vector<std::vector<Vec2>> randomLoops(std::mt19937& rng) {
  std::uniform_int_distribution<int> count(3, 200), many(24, 300);
  std::vector<std::vector<Vec2>> loops{randomStar(rng, 0, 0, 10, many(rng), true, 0.85)};
  const Vec2 centers[4] = {{-3, -3}, {3, -3}, {3, 3}, {-3, 3}};
  const int holes = int(rng() % 5);
  for (int h = 0; h < holes; ++h) {
    loops.push_back(randomStar(rng, centers[h].x(), centers[h].y(), 2.0, h == 0 ? many(rng) / 2 : count(rng), h % 2 == 0));
    if (h == 0) loops.push_back(randomStar(rng, centers[h].x(), centers[h].y(), 0.5, count(rng), true));
  }
  return loops;
}
}  // namespace

TEST(LoopTriangulator, MatchesCgalConstrainedDelaunayOnRandomLoops) {
  std::mt19937 rng(7);
  LoopTriangulator tri;
  std::vector<Tri> out;
  for (int trial = 0; trial < 200; ++trial) {
    const auto loops = randomLoops(rng);
    std::vector<Vec2> points;
    std::vector<std::uint32_t> sizes;
    for (const auto& l : loops) {
      points.insert(points.end(), l.begin(), l.end());
      sizes.push_back(std::uint32_t(l.size()));
    }
    // One triangulator for all trials: its kept buffers must not leak state between inputs.
    tri.triangulate(points, sizes, out);
    // Points in general position have exactly one constrained Delaunay triangulation.
    ASSERT_EQ(canonical(out), cgalTriangles(loops)) << "trial " << trial;
  }
}

TEST(LoopTriangulator, CocircularPointsStayConstrainedDelaunay) {
  // Polygonal circles: every point on one circle, the hardest case for the empty-circle test.
  const std::vector<std::vector<Vec2>> loops = {circle(0, 0, 10, 300), circle(-4, 0, 2, 64), circle(4, 0, 2, 64), circle(4, 0, 1, 17)};
  Triangulation2 t = triangulateLoops(loops);
  double expected = 0;
  for (std::size_t i = 0; i < loops.size(); ++i) expected += (i == 3 ? 1 : (i == 0 ? 1 : -1)) * polygonArea(loops[i]);
  EXPECT_NEAR(t.area(), expected, 1e-9);
  // Every loop edge is a triangle edge, and no interior edge has the far vertex strictly
  // inside its triangle's circumcircle.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> opposite;
  for (const auto& tr : t.triangles)
    for (int k = 0; k < 3; ++k) opposite[{tr[(k + 1) % 3], tr[(k + 2) % 3]}] = tr[k];
  std::set<std::pair<std::uint32_t, std::uint32_t>> loopEdges;
  std::uint32_t base = 0;
  for (const auto& l : loops) {
    for (std::uint32_t i = 0; i < l.size(); ++i) {
      const std::uint32_t a = base + i, b = base + (i + 1) % std::uint32_t(l.size());
      EXPECT_TRUE(opposite.count({a, b}) || opposite.count({b, a})) << "loop edge " << a << "-" << b;
      loopEdges.insert({std::min(a, b), std::max(a, b)});
    }
    base += std::uint32_t(l.size());
  }
  auto pt = [&](std::uint32_t i) { return K::Point_2(t.vertices[i].x(), t.vertices[i].y()); };
  for (const auto& [edge, c] : opposite) {
    const auto twin = opposite.find({edge.second, edge.first});
    if (twin == opposite.end() || loopEdges.count({std::min(edge.first, edge.second), std::max(edge.first, edge.second)})) continue;
    EXPECT_NE(CGAL::side_of_oriented_circle(pt(edge.first), pt(edge.second), pt(c), pt(twin->second)), CGAL::ON_POSITIVE_SIDE);
  }
}

TEST(LoopTriangulator, LoopsTouchingAtAVertexOrAnEdge) {
  // Two squares sharing a corner point (given twice, merged).
  Triangulation2 t = triangulateLoops({square(0, 0, 1), square(2, 2, 1)});
  EXPECT_NEAR(t.area(), 8.0, 1e-12);
  // A triangular hole whose corner lies on the middle of the outer square's bottom edge: that
  // constraint passes through a vertex and is split there.
  t = triangulateLoops({{{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{2, 0}, {1, 1}, {3, 1}}});
  EXPECT_NEAR(t.area(), 16.0 - 1.0, 1e-12);
  for (const auto& tr : t.triangles)
    for (auto v : tr) EXPECT_LT(v, 7u);
}

TEST(LoopTriangulator, KeepsNoStateAfterAnError) {
  LoopTriangulator tri;
  std::vector<Tri> out{{0, 1, 2}};
  const std::vector<Vec2> bowtie = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  const std::uint32_t four[] = {4};
  EXPECT_THROW(tri.triangulate(bowtie, four, out), Error);
  EXPECT_TRUE(out.empty());
  const std::uint32_t wrong[] = {5};
  EXPECT_THROW(tri.triangulate(bowtie, wrong, out), Error);
  const std::vector<Vec2> sq = square(0, 0, 1);
  tri.triangulate(sq, four, out);
  EXPECT_EQ(out.size(), 2u);
}

TEST(LoopTriangulator, HugeCoordinatesAreRejectedAndTinyOnesWork) {
  EXPECT_EQ(triangulateLoops({{{0, 0}, {1e306, 0}, {0, 1e306}}}).triangles.size(), 1u);  // exact even there
  EXPECT_THROW(triangulateLoops({{{0, 0}, {1.5e308, 0}, {0, 1.5e308}}}), Error);
  // Exact predicates do not care about scale: a loop a billionth of a unit across.
  const Triangulation2 t = triangulateLoops({circle(1e-9, 0, 1e-9, 50), circle(1e-9, 0, 1e-10, 20)});
  EXPECT_EQ(t.triangles.size(), 70u);
  EXPECT_GT(t.area(), 0);
}

TEST(LoopTriangulator, DegenerateIntegerLoopsAgreeWithCgal) {
  // Star loops snapped to an integer grid: repeated points, collinear runs, spikes, holes
  // touching the outer loop. Whatever we accept must be a proper triangulation of the same
  // region CGAL's triangulation covers; nothing may crash or hang.
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> count(3, 40);
  int accepted = 0;
  for (int trial = 0; trial < 400; ++trial) {
    auto snap = [](std::vector<Vec2> l) {
      for (auto& p : l) p = Vec2(std::round(p.x()), std::round(p.y()));
      return l;
    };
    std::vector<std::vector<Vec2>> loops{snap(randomStar(rng, 0, 0, 12, count(rng), true, 0.5))};
    if (trial % 2) loops.push_back(snap(randomStar(rng, double(trial % 5) - 2, 0, 4, count(rng), false, 0.5)));
    Triangulation2 ours;
    try {
      ours = triangulateLoops(loops);
    } catch (const Error&) {
      continue;  // crossing or overlapping edges: fine to refuse
    }
    ++accepted;
    for (const auto& tr : ours.triangles) {
      const Vec2 &a = ours.vertices[tr[0]], &b = ours.vertices[tr[1]], &c = ours.vertices[tr[2]];
      ASSERT_GT((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x(), 0) << "trial " << trial;
    }
    double reference = 0;
    try {
      for (const auto& t : cgalTriangles(loops)) {
        const Vec2 &a = ours.vertices[t[0]], &b = ours.vertices[t[1]], &c = ours.vertices[t[2]];
        reference += 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
      }
    } catch (const std::exception&) {
      ADD_FAILURE() << "trial " << trial << ": we triangulated loops CGAL rejects";
      continue;
    }
    EXPECT_NEAR(ours.area(), reference, 1e-9) << "trial " << trial;
  }
  EXPECT_GT(accepted, 100);
}
