// A divided solid through the rest of the system: plane cuts of its parts, the split.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <set>

#include "cutaway/cut/plane_cut.h"
#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/geometry/primitives.h"
#include "cutaway/section/section_plane.h"
#include "section/section_test_util.h"

using namespace cutaway;

namespace {

// Area of the triangles of group `group`.
double groupArea(const geometry::Mesh& m, std::uint32_t group) {
  double a = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    if (!m.groups.empty() && m.groups[t] == group) {
      const auto& tri = m.triangles[t];
      a += 0.5 * (m.positions[tri[1]] - m.positions[tri[0]]).cross(m.positions[tri[2]] - m.positions[tri[0]]).norm();
    }
  return a;
}

model::Model peach() {
  model::Model m;
  fixtures::addSolid(m, "peach", geometry::makeUvSphere(1.0, 96, 48), 80);
  fixtures::divideIn(m, {0, 1, 0, 0}, fixtures::circle(Vec2(0, 0), 0.9), {{"names", {"flesh", "skin"}}});
  fixtures::divideIn(m, {0, 1, 0, 0}, fixtures::circle(Vec2(0.05, 0.0), 0.3), {{"names", {"stone", "pulp"}}, {"region", "flesh"}, {"kind", "sweep"}});
  return m;
}

}  // namespace

TEST(SectionCut, ThreeRegionFruitShowsThreeCapsThatTileTheSection) {
  model::Model m = peach();
  model::Model whole;
  fixtures::addSolid(whole, "peach", geometry::makeUvSphere(1.0, 96, 48), 80);
  const nlohmann::json cut = {{"planes", {{1, 0, 0, -0.02}}}};
  model::applyOperation(m, fixtures::sectionOp("plane_cut", cut));
  model::applyOperation(whole, fixtures::sectionOp("plane_cut", cut));
  const double section = groupArea(*whole.region("peach").surface, cut::kGroupCap);
  ASSERT_GT(section, 3.0);
  double sum = 0;
  for (const char* name : {"skin", "pulp", "stone"}) {
    const model::Region& r = m.region(name);
    ASSERT_TRUE(r.visible) << name;
    const double a = groupArea(*r.surface, cut::kGroupCap);
    EXPECT_GT(a, 0.02) << name;
    sum += a;
    // The cap is drawn in the region's own material.
    ASSERT_GT(r.groupColors.size(), cut::kGroupCap);
    EXPECT_NEAR(r.groupColors[cut::kGroupCap].r, 0.85f * r.material.color.r, 1e-6) << name;
    const auto t = geometry::analyzeTopology(*r.surface);
    EXPECT_TRUE(t.watertight() && t.oriented()) << name;
  }
  EXPECT_NEAR(sum, section, 0.005 * section);
  EXPECT_NE(m.region("skin").material.color, m.region("pulp").material.color);
  EXPECT_NE(m.region("pulp").material.color, m.region("stone").material.color);
}

TEST(SectionCut, CuttingAwayTheFirstPartKeepsTheOther) {
  // The part that keeps the divided region's place (first in the model) may be cut away whole.
  model::Model m;
  fixtures::addSolid(m, "ball", geometry::makeUvSphere(1.0, 64, 32), 64);
  fixtures::divideIn(m, {0, 1, 0, 0}, fixtures::line(Vec2(0.3, -1.3), Vec2(0.3, 1.3)));
  ASSERT_EQ(m.regions().front().name, "ball-right");
  model::applyOperation(m, fixtures::sectionOp("plane_cut", {{"planes", {{1, 0, 0, -0.2}}}}));
  EXPECT_FALSE(m.region("ball-right").visible);
  EXPECT_TRUE(m.region("ball-left").visible);
  EXPECT_TRUE(geometry::analyzeTopology(*m.region("ball-left").surface).watertight());
  EXPECT_THROW(model::applyOperation(m, fixtures::sectionOp("plane_cut", {{"planes", {{1, 0, 0, 5}}}})), Error);
}

TEST(SectionPlane, SplitPlaneContainsTheViewRaysThroughTheStroke) {
  geometry::Camera cam;
  cam.eye = Vec3(0.3, 0.2, 4);
  cam.target = Vec3(0, 0, 0);
  const geometry::Stroke s({Vec2(400, 100), Vec2(402, 300), Vec2(400, 500)});
  const section::Plane p = section::splitPlane(cam, s, 1);
  for (const Vec2& q : {Vec2(400, 100), Vec2(400, 500)}) {
    const geometry::Ray r = cam.ray(q.x(), q.y());
    EXPECT_NEAR(p.distance(r.origin), 0, 1e-9);
    EXPECT_NEAR(p.distance(r.origin + 3 * r.direction), 0, 1e-9);
  }
  // The stroke runs down the screen: its left as the user sees it is screen +x.
  const geometry::Ray right = cam.ray(700, 300);
  EXPECT_GT(p.distance(right.origin + 4 * right.direction), 0);
  EXPECT_LT(section::splitPlane(cam, s, -1).distance(right.origin + 4 * right.direction), 0);
  // A wobbly or tiny stroke is refused.
  EXPECT_THROW(section::splitPlane(cam, geometry::Stroke({Vec2(400, 100), Vec2(480, 300), Vec2(400, 500)}), 1), Error);
  EXPECT_THROW(section::splitPlane(cam, geometry::Stroke({Vec2(400, 100), Vec2(401, 101)}), 1), Error);
}

TEST(SectionPlane, SplitDeactivatesOneSideAndDivideDrawsOnTheSection) {
  model::Model m;
  fixtures::addSolid(m, "ball", geometry::makeUvSphere(1.0, 64, 32), 64);
  geometry::Camera cam;
  cam.eye = Vec3(0, 0, 4);
  const Vec3 c = cam.project(Vec3::Zero());
  model::Operation split{"split", {geometry::Stroke({Vec2(c.x(), 50), Vec2(c.x() + 1, c.y()), Vec2(c.x(), 550)})}, cam, {}};
  nlohmann::json report;
  model::OperationContext ctx;
  ctx.report = &report;
  model::applyOperation(m, split, ctx);
  const model::Region& ball = m.region("ball");
  ASSERT_EQ(ball.deactivatedParts.size(), 1u);
  // The screen stroke runs down the middle: its left is screen +x (world +x); that half hides.
  double maxX = -1e300;
  for (const Vec3& x : ball.surface->positions) maxX = std::max(maxX, x.x());
  EXPECT_LT(maxX, 0.05);
  // The camera turns to face the section: looking down -x at it from the removed side.
  const geometry::Camera faced = report["section_camera"].get<geometry::Camera>();
  EXPECT_NEAR(faced.forward().dot(Vec3(-1, 0, 0)), 1.0, 1e-6);
  // A closed stroke drawn in that view lands on the section and divides it.
  const Vec3 center = faced.project(Vec3(0, 0.1, 0));
  std::vector<Vec2> ring;
  for (int i = 0; i < 40; ++i) ring.push_back(Vec2(center.x(), center.y()) + 60.0 * Vec2(std::cos(i * M_PI / 20), std::sin(i * M_PI / 20)));
  model::applyOperation(m, model::Operation{"divide", {geometry::Stroke(ring)}, faced, {{"names", {"pit", "flesh"}}}}, ctx);
  EXPECT_EQ(m.region("pit").deactivatedParts.size(), 1u);  // the parts keep the section open
  for (const Vec3& x : m.region("pit").surface->positions) EXPECT_LT(x.x(), 0.05);
  EXPECT_EQ(m.region("pit").parent, "ball");
  // A split that misses the model is refused and changes nothing.
  const auto before = m.digest();
  model::Operation miss{"split", {geometry::Stroke({Vec2(5, 50), Vec2(5, 550)})}, cam, {}};
  EXPECT_THROW(model::applyOperation(m, miss), Error);
  EXPECT_EQ(m.digest(), before);
  // unsplit: the whole divided model again, the pit's surface inside the ball still the
  // flesh's cavity vertex for vertex, and the two solids together the ball.
  model::applyOperation(m, fixtures::sectionOp("unsplit", nlohmann::json::object()));
  const geometry::Mesh &pit = *m.region("pit").surface, &flesh = *m.region("flesh").surface;
  EXPECT_TRUE(m.region("pit").deactivatedParts.empty() && m.region("flesh").deactivatedParts.empty());
  double maxPit = -1e300;
  for (const Vec3& x : pit.positions) maxPit = std::max(maxPit, x.x());
  EXPECT_GT(maxPit, 0.3);  // the hidden half of the pit is back
  std::set<std::array<double, 3>> fleshVertices;
  for (const Vec3& x : flesh.positions) fleshVertices.insert({x.x(), x.y(), x.z()});
  // (The swept pit reaches the ball's surface at both ends: there it borders the outside.)
  std::size_t inner = 0;
  for (const Vec3& x : pit.positions)
    if (x.norm() < 0.9) {
      ++inner;
      ASSERT_TRUE(fleshVertices.count({x.x(), x.y(), x.z()})) << "a pit vertex off the flesh's cavity at " << x.transpose();
    }
  EXPECT_GT(inner, pit.positions.size() / 2);
  for (const auto* mesh : {&pit, &flesh}) EXPECT_TRUE(geometry::analyzeTopology(*mesh).watertight());
  EXPECT_NEAR(geometry::signedVolume(pit) + geometry::signedVolume(flesh), 4.0 / 3.0 * M_PI, 0.02 * 4.0 / 3.0 * M_PI);
  // Nothing left to show: refused, unchanged.
  const auto whole = m.digest();
  EXPECT_THROW(model::applyOperation(m, fixtures::sectionOp("unsplit", nlohmann::json::object())), Error);
  EXPECT_EQ(m.digest(), whole);
}
