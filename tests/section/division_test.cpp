// Space division (owada2008 section 6) through the divide operation: offset, sweep and open
// strokes on solids voxelized from meshes made in code, against analytic shapes.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "cutaway/error.h"
#include "cutaway/geometry/closest_point.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/geometry/primitives.h"
#include "cutaway/geometry/stroke.h"
#include "cutaway/section/division.h"
#include "fixtures/mesh_fixtures.h"
#include "section/section_test_util.h"

using namespace cutaway;
using fixtures::circle;
using fixtures::divideIn;
using fixtures::line;

namespace {

const nlohmann::json kPlaneY = {0, 1, 0, 0};  // y = 0; section coordinates (x, -z)
const nlohmann::json kPlaneZ = {0, 0, 1, 0};  // z = 0; section coordinates (x, y)

double voxel(const model::Model& m, const std::string& name) { return m.region(name).volume->transform().voxelSize; }

void expectClosed(const geometry::Mesh& mesh, const std::string& what) {
  const auto t = geometry::analyzeTopology(mesh);
  EXPECT_TRUE(t.watertight() && t.manifold() && t.oriented()) << what;
}

// Distance from p to the nearest triangle of `mesh` (brute force).
double distanceToMesh(const geometry::Mesh& mesh, const Vec3& p) {
  double best = 1e300;
  for (const auto& t : mesh.triangles)
    best = std::min(best, (geometry::closestPointOnTriangle(p, mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]) - p).norm());
  return best;
}

}  // namespace

TEST(Divide, OffsetCircleInASphereGivesAConcentricSphere) {
  model::Model m;
  fixtures::addSolid(m, "fruit", geometry::makeUvSphere(1.0, 96, 48), 80);
  const double h = voxel(m, "fruit"), d = 0.25;
  const auto report = divideIn(m, kPlaneY, circle(Vec2(0, 0), 1.0 - d), {{"names", {"core", "flesh"}}});
  EXPECT_EQ(report["kind"], "offset");
  EXPECT_NEAR(report["depth"].get<double>(), d, h);
  ASSERT_TRUE(m.find("core") && m.find("flesh"));
  EXPECT_FALSE(m.find("fruit"));
  EXPECT_EQ(m.region("core").parent, "fruit");
  EXPECT_EQ(m.region("flesh").parent, "fruit");
  const geometry::Mesh& core = *m.region("core").surface;
  for (const Vec3& x : core.positions) ASSERT_NEAR(x.norm(), 1.0 - d, h) << x.transpose();
  expectClosed(core, "core");
  expectClosed(*m.region("flesh").surface, "flesh");
  // The flesh's inner wall is the core's surface, vertex for vertex and triangle for triangle.
  EXPECT_EQ(fixtures::sharedVertices(core, *m.region("flesh").surface), core.positions.size());
  EXPECT_EQ(fixtures::trianglesFoundReversed(core, *m.region("flesh").surface), core.triangles.size());
  const double shell = 4.0 / 3.0 * M_PI * (1 - std::pow(1 - d, 3));
  EXPECT_NEAR(geometry::signedVolume(*m.region("flesh").surface), shell, 0.05 * shell);
}

TEST(Divide, OffsetInABoxIsTheInsetBox) {
  model::Model m;
  fixtures::addSolid(m, "box", geometry::makeBox(Vec3(2, 1.4, 1.2)), 96);
  const double h = voxel(m, "box"), d = 0.2;
  // The section y = 0 is the rectangle |x| < 1, |z| < 0.6: its inset by d.
  nlohmann::json rect = nlohmann::json::array();
  const double ax = 1 - d, az = 0.6 - d;
  for (int i = 0; i < 40; ++i) rect.push_back({-ax + 2 * ax * i / 40.0, -az});
  for (int i = 0; i < 24; ++i) rect.push_back({ax, -az + 2 * az * i / 24.0});
  for (int i = 0; i < 40; ++i) rect.push_back({ax - 2 * ax * i / 40.0, az});
  for (int i = 0; i < 24; ++i) rect.push_back({-ax, az - 2 * az * i / 24.0});
  const auto report = divideIn(m, kPlaneY, rect);
  EXPECT_EQ(report["kind"], "offset");
  const geometry::Mesh& inner = *m.region("box-inner").surface;
  // Every vertex lies d inside the box (the inset box; smoothing rounds its edges a little).
  for (const Vec3& x : inner.positions) {
    const double depth = std::min({1.0 - std::abs(x.x()), 0.7 - std::abs(x.y()), 0.6 - std::abs(x.z())});
    ASSERT_NEAR(depth, d, 1.5 * h) << x.transpose();
  }
  expectClosed(inner, "inner box");
}

TEST(Divide, OffsetInANonConvexMeshFollowsItsSurface) {
  // An imported, non-convex solid: a torus, its tube cut by the plane z = 0 at x = +-1.
  const geometry::Mesh torus = geometry::makeTorus(1.0, 0.4, 64, 32);
  model::Model m;
  fixtures::addSolid(m, "ring", torus, 96);
  const double h = voxel(m, "ring"), d = 0.15;
  const auto report = divideIn(m, kPlaneZ, circle(Vec2(1.0, 0), 0.4 - d));
  EXPECT_EQ(report["kind"], "offset");
  const geometry::Mesh& inner = *m.region("ring-inner").surface;
  std::size_t checked = 0;
  for (std::size_t i = 0; i < inner.positions.size(); i += 7, ++checked)
    ASSERT_NEAR(distanceToMesh(torus, inner.positions[i]), d, 1.5 * h) << inner.positions[i].transpose();
  EXPECT_GT(checked, 100u);
  // One component: the whole inner tube, all the way round.
  EXPECT_EQ(geometry::analyzeTopology(inner).components, 1u);
  EXPECT_EQ(geometry::analyzeTopology(inner).genus(), 1);
}

TEST(Divide, OffsetKeepsOnlyTheComponentNearestTheStroke) {
  geometry::Mesh two = geometry::makeUvSphere(0.5, 64, 32);
  geometry::Mesh other = two;
  other.transform(Mat3::Identity(), Vec3(1.2, 0, 0));
  two.append(other);
  model::Model m;
  fixtures::addSolid(m, "pair", two, 96);
  divideIn(m, kPlaneY, circle(Vec2(1.2, 0), 0.35), {{"names", {"pit", "flesh"}}});
  for (const Vec3& x : m.region("pit").surface->positions) ASSERT_NEAR((x - Vec3(1.2, 0, 0)).norm(), 0.35, 2 * voxel(m, "pit"));
}

TEST(Divide, SweepInACylinderReachesBothEnds) {
  // A cylinder along y (the section normal), |y| < 1; an off-center circle on y = 0.
  model::Model m;
  fixtures::addSolid(m, "tube", geometry::makeCylinder(0.6, 2.0, 96), 96);
  const double h = voxel(m, "tube");
  const auto report = divideIn(m, kPlaneY, circle(Vec2(0.25, 0), 0.2));
  EXPECT_EQ(report["kind"], "sweep");
  const geometry::Mesh& core = *m.region("tube-inner").surface;
  double lo = 1e300, hi = -1e300;
  for (const Vec3& x : core.positions) {
    lo = std::min(lo, x.y());
    hi = std::max(hi, x.y());
    // A straight tube: the contour keeps its place and size.
    if (std::abs(x.y()) < 0.5) ASSERT_NEAR(std::hypot(x.x() - 0.25, x.z()), 0.2, 1.5 * h) << x.transpose();
  }
  EXPECT_GT(hi, 0.8);
  EXPECT_LT(lo, -0.8);
  EXPECT_LT(hi, 1.0);
  EXPECT_GT(lo, -1.0);
  expectClosed(core, "swept core");
}

TEST(Divide, SweepInABentTubeFollowsTheBend) {
  // The torus's tube at x = 1 runs along z there and bends round the y axis.
  const geometry::Mesh torus = geometry::makeTorus(1.0, 0.35, 96, 32);
  model::Model m;
  fixtures::addSolid(m, "ring", torus, 112);
  const auto report = divideIn(m, kPlaneZ, circle(Vec2(1.12, 0.05), 0.12));
  EXPECT_EQ(report["kind"], "sweep");
  const geometry::Mesh& vessel = *m.region("ring-inner").surface;
  double reach = 0;
  for (const Vec3& x : vessel.positions) {
    // Inside the tube everywhere: distance to the core circle below the tube radius.
    const double toCore = std::hypot(std::hypot(x.x(), x.z()) - 1.0, x.y());
    ASSERT_LT(toCore, 0.35 + 0.5 * voxel(m, "ring-inner")) << x.transpose();
    // On the section itself the vessel is the drawn circle, wherever the sweep went.
    if (std::abs(x.z()) < 0.01) ASSERT_NEAR(std::hypot(x.x() - 1.12, x.y() - 0.05), 0.12, 1.5 * voxel(m, "ring-inner")) << x.transpose();
    reach = std::max(reach, std::abs(std::atan2(x.z(), x.x())));
  }
  // It went round the bend: a straight sweep along z would leave the tube within 0.6 rad.
  EXPECT_GT(reach, 0.8);
}

TEST(Divide, SweepInAConeShrinksAndNeverGrows) {
  model::Model m;
  fixtures::addSolid(m, "cone", fixtures::makeCone(0.8, 2.0), 96);
  const double h = voxel(m, "cone");
  // Section y = -0.5 (the cone's radius there is 0.6); plane coordinates are (x, -z).
  const auto report = divideIn(m, nlohmann::json{0, 1, 0, 0.5}, circle(Vec2(0.15, 0), 0.25));
  EXPECT_EQ(report["kind"], "sweep");
  const geometry::Mesh& core = *m.region("cone-inner").surface;
  // Radius of the core's cross-section by height, from its vertices' distance to the axis of
  // the drawn circle's center line.
  std::vector<double> radius(40, 0.0);
  double top = -1e300;
  for (const Vec3& x : core.positions) {
    const int bin = int((x.y() + 1.0) / 2.0 * 40);
    if (bin >= 0 && bin < 40) radius[std::size_t(bin)] = std::max(radius[std::size_t(bin)], std::hypot(x.x(), x.z()));
    top = std::max(top, x.y());
  }
  // Never larger than the drawn contour's reach (0.4 from the axis) and always inside the cone.
  for (const Vec3& x : core.positions) {
    ASSERT_LT(std::hypot(x.x(), x.z()), 0.4 + 1.5 * h);
    ASSERT_LT(std::hypot(x.x(), x.z()), 0.8 * (1.0 - x.y()) / 2.0 + 0.5 * h);
  }
  // It shrinks toward the apex: the upper half of the core is narrower than the lower.
  EXPECT_LT(radius[30], radius[18]);
  // And stops before the apex (y = 1), where the scale gets too small.
  EXPECT_LT(top, 0.95);
  EXPECT_GT(top, 0.0);
}

TEST(Divide, OpenLineDividesASphereInTwo) {
  model::Model m;
  fixtures::addSolid(m, "ball", geometry::makeUvSphere(1.0, 96, 48), 80);
  const double whole = geometry::signedVolume(*m.region("ball").surface);
  const auto report = divideIn(m, kPlaneY, line(Vec2(0.3, -1.3), Vec2(0.3, 1.3)));
  EXPECT_EQ(report["kind"], "open");
  const double a = geometry::signedVolume(*m.region("ball-left").surface), b = geometry::signedVolume(*m.region("ball-right").surface);
  EXPECT_NEAR(a + b, whole, 0.005 * whole);
  EXPECT_GT(a, 0.05 * whole);
  EXPECT_GT(b, 0.05 * whole);
  expectClosed(*m.region("ball-left").surface, "left");
  expectClosed(*m.region("ball-right").surface, "right");
  EXPECT_GT(fixtures::sharedVertices(*m.region("ball-left").surface, *m.region("ball-right").surface), 100u);
}

TEST(Divide, OpenStrokeWithTheModifierIsSweptPerpendicularToTheSection) {
  model::Model m;
  fixtures::addSolid(m, "ball", geometry::makeUvSphere(1.0, 96, 48), 80);
  const double h = voxel(m, "ball");
  divideIn(m, kPlaneY, line(Vec2(0.3, -1.3), Vec2(0.3, 1.3)), {{"sweep", true}});
  // The interface is the plane x = 0.3 (perpendicular to the section y = 0).
  const geometry::Mesh &a = *m.region("ball-left").surface, &b = *m.region("ball-right").surface;
  std::vector<Vec3> pb = b.positions;
  std::size_t onInterface = 0;
  for (const Vec3& x : a.positions)
    if (std::find(pb.begin(), pb.end(), x) != pb.end()) {
      ++onInterface;
      ASSERT_NEAR(x.x(), 0.3, 0.5 * h) << x.transpose();
    }
  EXPECT_GT(onInterface, 200u);
}

TEST(Divide, OpenStrokeWithoutTheModifierBulgesLikeItsSilhouette) {
  // A bent line across the sphere's section: without the modifier the surface's offset from
  // the chord falls to 0 toward the sphere's surface along the normal; with it, it stays.
  model::Model plain, swept;
  for (model::Model* m : {&plain, &swept}) fixtures::addSolid(*m, "ball", geometry::makeUvSphere(1.0, 96, 48), 80);
  nlohmann::json bent = nlohmann::json::array();
  for (int i = 0; i <= 40; ++i) {
    const double t = -1.3 + 2.6 * i / 40.0;
    bent.push_back({0.4 * std::max(0.0, 1 - t * t), t});  // bulges to +x at the center
  }
  divideIn(plain, kPlaneY, bent);
  divideIn(swept, kPlaneY, bent, {{"sweep", true}});
  auto bulgeAt = [](const model::Model& m, double y) {  // the interface's largest x near height y
    double best = -1e300;
    const geometry::Mesh &a = *m.region("ball-left").surface, &b = *m.region("ball-right").surface;
    std::vector<Vec3> pb = b.positions;
    std::sort(pb.begin(), pb.end(), [](const Vec3& p, const Vec3& q) { return std::tie(p.x(), p.y(), p.z()) < std::tie(q.x(), q.y(), q.z()); });
    for (const Vec3& x : a.positions)
      if (std::abs(x.y() - y) < 0.02 && std::abs(x.z()) < 0.1 &&
          std::binary_search(pb.begin(), pb.end(), x, [](const Vec3& p, const Vec3& q) { return std::tie(p.x(), p.y(), p.z()) < std::tie(q.x(), q.y(), q.z()); }))
        best = std::max(best, x.x());
    return best;
  };
  EXPECT_NEAR(bulgeAt(plain, 0.0), 0.4, 0.05);  // on the section: the stroke
  EXPECT_NEAR(bulgeAt(swept, 0.0), 0.4, 0.05);
  // Toward the sphere's surface along the normal it flattens as an ellipse, to 0 where the
  // ball ends above the stroke's point (y = sqrt(1 - 0.4^2)).
  EXPECT_NEAR(bulgeAt(plain, 0.7), 0.4 * std::sqrt(1 - 0.49 / 0.84), 0.04);
  EXPECT_NEAR(bulgeAt(swept, 0.7), 0.4, 0.05);   // swept: the same everywhere
}

TEST(Divide, AClosedStrokeDrawnPastItsStartIsTrimmedToItsLoop) {
  // A hand closing a circle goes on past where it started (here by 30 degrees).
  std::vector<Vec2> pts;
  for (int i = 0; i <= 52; ++i) pts.push_back(0.5 * Vec2(std::cos(i * M_PI / 24), std::sin(i * M_PI / 24)) + Vec2(0, 0.02 * i / 52.0));
  const std::vector<Vec2> loop = geometry::closeLoop(geometry::Stroke(pts)).loop.points();
  ASSERT_LT(loop.size(), pts.size());
  EXPECT_LT((loop.front() - loop.back()).norm(), 0.1);
  EXPECT_FALSE(geometry::Stroke(loop, true).selfIntersects());
  // A loop run back over its own start (the last points on the first ones) too.
  std::vector<Vec2> over;
  for (int i = 0; i <= 50; ++i) over.push_back(Vec2(std::cos(i * M_PI / 24), std::sin(i * M_PI / 24)));
  ASSERT_TRUE(geometry::Stroke(over).selfIntersects());
  const std::vector<Vec2> loop2 = geometry::closeLoop(geometry::Stroke(over)).loop.points();
  EXPECT_FALSE(geometry::Stroke(loop2, true).selfIntersects());
  EXPECT_NEAR(double(loop2.size()), 48.0, 1.0);  // one turn (ties between coinciding points decide the seam)
  // A stroke that does not overshoot is kept as it is.
  const std::vector<Vec2> open = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0.5}, {0.2, 0.4}, {0.3, 0.45}, {0.35, 0.5}};
  EXPECT_EQ(geometry::closeLoop(geometry::Stroke(open)).loop.points(), open);
  // And the division takes it as the circle.
  model::Model m;
  fixtures::addSolid(m, "fruit", geometry::makeUvSphere(1.0, 64, 32), 64);
  nlohmann::json j = nlohmann::json::array();
  for (const Vec2& p : pts) j.push_back({p.x(), p.y()});
  EXPECT_EQ(divideIn(m, kPlaneY, j)["kind"], "offset");
}

TEST(Divide, BadStrokesChangeNothing) {
  model::Model m;
  fixtures::addSolid(m, "ball", geometry::makeUvSphere(1.0, 48, 24), 48);
  const auto before = m.digest();
  auto expectStrokeError = [&](nlohmann::json pts, const std::string& words) {
    try {
      divideIn(m, kPlaneY, std::move(pts));
      ADD_FAILURE() << "no error for: " << words;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
    EXPECT_EQ(m.digest(), before);
  };
  expectStrokeError(line(Vec2(0, 0), Vec2(0.01, 0), 3), "too short");
  nlohmann::json bowtie = {{-0.5, -0.5}, {0.5, 0.5}, {0.5, -0.5}, {-0.5, 0.5}, {-0.5, -0.45}};
  expectStrokeError(bowtie, "crosses itself");
  expectStrokeError(circle(Vec2(5, 5), 0.2), "outside");
  expectStrokeError(circle(Vec2(0.8, 0), 0.5), "crosses the region's boundary");
  expectStrokeError(line(Vec2(0, 0), Vec2(0, 1.4)), "start and end outside");
  expectStrokeError({{0, 0}, {std::nan(""), 0}, {0.2, 0.1}}, "finite");
  expectStrokeError({{-1e9, 0}, {0, 0.5}, {1e9, 0}}, "far off");  // would be billions of samples
  EXPECT_THROW(divideIn(m, {0, 0, 0, 0}, circle(Vec2(0, 0), 0.5)), Error);
}

TEST(Divide, DividedRegionDividesAgain) {
  model::Model m;
  fixtures::addSolid(m, "peach", geometry::makeUvSphere(1.0, 96, 48), 80);
  divideIn(m, kPlaneY, circle(Vec2(0, 0), 0.92), {{"names", {"flesh", "skin"}}});
  divideIn(m, kPlaneY, circle(Vec2(0.05, 0.02), 0.3), {{"names", {"stone", "pulp"}}, {"kind", "sweep"}, {"region", "flesh"}});
  EXPECT_EQ(m.region("stone").parent, "flesh");
  EXPECT_EQ(m.region("pulp").parent, "flesh");
  const double total = geometry::signedVolume(*m.region("skin").surface) + geometry::signedVolume(*m.region("pulp").surface) +
                       geometry::signedVolume(*m.region("stone").surface);
  EXPECT_NEAR(total, 4.0 / 3.0 * M_PI, 0.02 * 4.0 / 3.0 * M_PI);
  // The stone's surface is its neighbours' (the pulp's, and the skin's where the sweep reached
  // the flesh's boundary), vertex for vertex, but along the lines where all three meet: there
  // each part's marching cubes sees a different pair of fields, and they agree within a voxel.
  geometry::Mesh neighbours = *m.region("pulp").surface;
  neighbours.append(*m.region("skin").surface);
  const geometry::Mesh& stone = *m.region("stone").surface;
  const std::size_t shared = fixtures::sharedVertices(stone, neighbours);
  EXPECT_GT(shared, stone.positions.size() * 9 / 10);
  const double h = voxel(m, "stone");
  // Every stone vertex within a voxel of a neighbour's vertex (those bucketed in cells of a
  // voxel, so only the 27 cells around each vertex are searched: exact, and fast under ASan).
  std::map<std::array<long, 3>, std::vector<Vec3>> cells;
  auto cellOf = [h](const Vec3& p) { return std::array<long, 3>{long(std::floor(p.x() / h)), long(std::floor(p.y() / h)), long(std::floor(p.z() / h))}; };
  for (const Vec3& y : neighbours.positions) cells[cellOf(y)].push_back(y);
  std::size_t far = 0;
  for (const Vec3& x : stone.positions) {
    const auto c = cellOf(x);
    bool near = false;
    for (long dz = -1; dz <= 1 && !near; ++dz)
      for (long dy = -1; dy <= 1 && !near; ++dy)
        for (long dx = -1; dx <= 1 && !near; ++dx) {
          const auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == cells.end()) continue;
          for (const Vec3& y : it->second) near = near || (x - y).norm() <= h;
        }
    far += !near;
  }
  EXPECT_EQ(far, 0u);
}
