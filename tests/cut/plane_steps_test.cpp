// The named steps of a plane cut, each on its own: the plane pass, cap edges, loop chaining,
// cap triangulation, and the cross-section loops that section division and painting read.

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "cutaway/cut/cap_loops.h"
#include "cutaway/cut/plane_split.h"
#include "cutaway/error.h"
#include "fixtures/mesh_fixtures.h"

namespace cutaway::cut {
namespace {

using geometry::Mesh;

SplitMesh unsplit(const Mesh& m) {
  SplitMesh s;
  s.mesh = m;
  s.mesh.clearAttributes();
  s.mesh.groups.assign(m.triangles.size(), kGroupOuter);
  s.onPlane.assign(m.positions.size(), 0);
  s.side.assign(m.triangles.size(), 0);
  return s;
}

// Two corners have the same id in `table` exactly when they are the same undirected edge.
void expectConsistentEdgeIds(const Mesh& m, const EdgeTable& table) {
  ASSERT_EQ(table.cornerEdge.size(), 3 * m.triangles.size());
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> idOf;
  std::map<std::uint32_t, std::pair<std::uint32_t, std::uint32_t>> edgeOf;
  for (std::size_t c = 0; c < table.cornerEdge.size(); ++c) {
    const auto& t = m.triangles[c / 3];
    const std::uint32_t a = t[c % 3], b = t[(c + 1) % 3];
    const auto key = std::make_pair(std::min(a, b), std::max(a, b));
    const auto id = table.cornerEdge[c];
    auto [it, fresh] = idOf.emplace(key, id);
    EXPECT_EQ(it->second, id) << "edge " << a << "-" << b << " has two ids";
    auto [jt, freshId] = edgeOf.emplace(id, key);
    EXPECT_EQ(jt->second, key) << "id " << id << " names two edges";
  }
}

double loopArea(const PlaneLoops& loops, std::size_t k) {
  std::size_t begin = 0;
  for (std::size_t j = 0; j < k; ++j) begin += loops.sizes[j];
  double area = 0;
  for (std::size_t a = 0; a < loops.sizes[k]; ++a) {
    const Vec2& u = loops.points[begin + a];
    const Vec2& w = loops.points[begin + (a + 1) % loops.sizes[k]];
    area += 0.5 * (u.x() * w.y() - w.x() * u.y());
  }
  return area;
}

TEST(PlaneSplit, AMiddlePassSplitsEveryCrossedTriangleAndDerivesItsEdgeTable) {
  const Mesh cube = fixtures::unitCube();  // 12 triangles, 18 edges, corners at +-0.5
  const SplitMesh in = unsplit(cube);
  const EdgeTable edges = buildEdgeTable(in.mesh);
  EXPECT_EQ(edges.edgeCount, 18u);
  expectConsistentEdgeIds(in.mesh, edges);
  SplitMesh out;
  EdgeTable next;
  CapStats stats;
  SplitScratch scratch;
  splitByPlane(in, edges, Vec3(0, 0, 1), -0.1, 1e-12, 0, false, 1, out, next, stats, scratch);
  // z = 0.1 crosses the 4 vertical edges and the 4 side diagonals: 8 points; each of the 8 side
  // triangles becomes a triangle and a quad (3 triangles), top and bottom stay whole.
  EXPECT_EQ(stats.intersectionPoints, 8u);
  EXPECT_EQ(out.mesh.positions.size(), 16u);
  EXPECT_EQ(out.mesh.triangles.size(), 8u * 3 + 4);
  EXPECT_EQ(out.onPlane.size(), out.mesh.positions.size());
  std::size_t onPlane = 0;
  for (auto b : out.onPlane) onPlane += b & 1;
  EXPECT_EQ(onPlane, 8u);
  std::size_t removedSide = 0;
  for (std::size_t t = 0; t < out.side.size(); ++t) removedSide += out.side[t] & 1;
  EXPECT_GT(removedSide, 0u);
  EXPECT_LT(removedSide, out.side.size());
  expectConsistentEdgeIds(out.mesh, next);
}

TEST(PlaneSplit, TheLastPassDropsTheRemovedSideAndCompacts) {
  const Mesh cube = fixtures::unitCube();
  const SplitMesh in = unsplit(cube);
  SplitMesh out;
  EdgeTable unused;
  CapStats stats;
  SplitScratch scratch;
  splitByPlane(in, buildEdgeTable(in.mesh), Vec3(0, 0, 1), -0.1, 1e-12, 0, true, 1, out, unused, stats, scratch);
  for (const auto& p : out.mesh.positions) EXPECT_LE(p.z(), 0.1 + 1e-12);
  // Bottom 4 corners and the 8 points; the bottom face and the 8 side pieces below the plane.
  EXPECT_EQ(out.mesh.positions.size(), 12u);
  EXPECT_EQ(out.mesh.triangles.size(), 2u + 4u * 3);  // the bottom face and each side face's 3 triangles below
}

TEST(CapLoops, CapEdgesCancelTwinsAndRunAgainstTheSurface) {
  // Two triangles in the plane z = 0 sharing the edge 1-2: only the outline remains, reversed.
  const std::vector<Tri> tris{{0, 1, 2}, {2, 1, 3}};
  const std::vector<std::uint8_t> onPlane(4, 1);
  std::vector<Edge> edges;
  CapScratch scratch;
  collectCapEdges(tris, 4, onPlane, 0, edges, scratch);
  ASSERT_EQ(edges.size(), 4u);
  for (const auto& e : edges) EXPECT_FALSE((e[0] == 1 && e[1] == 2) || (e[0] == 2 && e[1] == 1));
  for (const auto& e : edges) EXPECT_TRUE((e == Edge{1, 0}) || (e == Edge{0, 2}) || (e == Edge{2, 3}) || (e == Edge{3, 1})) << e[0] << "-" << e[1];
  // The same edge twice in one direction is not a manifold section.
  const std::vector<Tri> twice{{0, 1, 2}, {0, 1, 3}};
  edges.clear();
  EXPECT_THROW(collectCapEdges(twice, 4, onPlane, 0, edges, scratch), Error);
}

TEST(CapLoops, ChainsPinchedLoopsAndRejectsOpenOnes) {
  // Two squares touching at vertex 0 (a figure eight), counter-clockwise in x, y.
  const std::vector<Vec3> p{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 0, 0}, {-1, -1, 0}, {0, -1, 0}};
  const std::vector<Edge> edges{{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 6}, {6, 5}, {5, 4}, {4, 0}};
  PlaneFrame frame{Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  PlaneLoops loops;
  CapScratch scratch;
  chainLoops(edges, p, frame, 0, loops, scratch);
  ASSERT_EQ(loops.loopCount(), 2u);
  EXPECT_EQ(loops.sizes[0] + loops.sizes[1], 8u);
  EXPECT_EQ(loops.holes, 1u);  // the second square runs clockwise
  EXPECT_NEAR(std::abs(loopArea(loops, 0)) + std::abs(loopArea(loops, 1)), 2.0, 1e-12);
  const std::vector<Edge> open{{0, 1}, {1, 2}, {2, 3}};
  try {
    chainLoops(open, p, frame, 1, loops, scratch);
    FAIL() << "an open outline was chained";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("plane 2 does not close"), std::string::npos) << e.what();
  }
}

TEST(CapLoops, TriangulatesASquareWithAHoleByTheEvenOddRule) {
  PlaneLoops loops;
  loops.points = {{0, 0}, {4, 0}, {4, 4}, {0, 4}, {1, 1}, {1, 3}, {3, 3}, {3, 1}};
  for (std::uint32_t i = 0; i < 8; ++i) loops.ids.push_back(100 + i);
  loops.sizes = {4, 4};
  geometry::LoopTriangulator triangulator;
  std::vector<Tri> scratch, out;
  triangulateCap(loops, 0, triangulator, scratch, out);
  double area = 0;
  for (const auto& t : out) {
    Vec2 q[3];
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(t[k], 100u);
      q[k] = loops.points[t[k] - 100];
    }
    area += 0.5 * ((q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x());
  }
  EXPECT_NEAR(area, 16.0 - 4.0, 1e-12);
  EXPECT_EQ(out.size(), 8u);  // 8 points, 2 loops: 8 + 2 * 2 - 4 triangles
}

TEST(SectionLoops, ASphereCutOffCenterIsOneCircle) {
  const Mesh sphere = fixtures::unitSphere();
  const PlaneLoops loops = sectionLoops(sphere, Plane{Vec3(0, 0, 1), -0.3});
  ASSERT_EQ(loops.loopCount(), 1u);
  EXPECT_EQ(loops.holes, 0u);
  const double r = std::sqrt(1 - 0.09);
  for (const auto& q : loops.points) EXPECT_NEAR(q.norm(), r, 2e-3);
  EXPECT_NEAR(loopArea(loops, 0), M_PI * r * r, 0.01 * M_PI * r * r);
}

TEST(SectionLoops, ATorusGivesAnAnnulusAcrossItsAxisAndTwoDiscsAlongIt) {
  const Mesh torus = fixtures::standardTorus();  // axis y, major radius 1, minor 0.35
  const PlaneLoops ring = sectionLoops(torus, Plane{Vec3(0, 1, 0), 0});
  ASSERT_EQ(ring.loopCount(), 2u);
  EXPECT_EQ(ring.holes, 1u);
  const double annulus = M_PI * (1.35 * 1.35 - 0.65 * 0.65);
  EXPECT_NEAR(loopArea(ring, 0) + loopArea(ring, 1), annulus, 0.01 * annulus);
  const PlaneLoops discs = sectionLoops(torus, Plane{Vec3(1, 0, 0), 0});
  ASSERT_EQ(discs.loopCount(), 2u);
  EXPECT_EQ(discs.holes, 0u);
  EXPECT_NEAR(loopArea(discs, 0), M_PI * 0.35 * 0.35, 0.01 * M_PI * 0.35 * 0.35);
  const PlaneLoops none = sectionLoops(torus, Plane{Vec3(1, 0, 0), 5});  // misses
  EXPECT_EQ(none.loopCount(), 0u);
}

}  // namespace
}  // namespace cutaway::cut
