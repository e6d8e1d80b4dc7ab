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
