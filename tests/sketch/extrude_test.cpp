#include "cutaway/sketch/extrude.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/model/history.h"
#include "cutaway/sketch/sketch_volume.h"
#include "fixtures/sketch_fixtures.h"

using namespace cutaway;
using namespace cutaway::model;
using geometry::Stroke;

namespace {

using fixtures::frontCamera;

using fixtures::circleStroke;

// A ball of radius 0.5 (100 px) at the origin.
History ball() {
  History h;
  h.apply(Operation{"create", {circleStroke(100)}, frontCamera(), {{"resolution", 80}}});
  return h;
}

using fixtures::body;
double volumeOf(const History& h) { return geometry::signedVolume(body(h)); }
geometry::MeshTopology topo(const History& h) { return geometry::analyzeTopology(body(h)); }

// The contour (radius 25 px at the screen center) projected on the ball, and the camera that
// shows it edge-on.
std::pair<sketch::SurfaceContour, geometry::Camera> frontContour(const History& h) {
  auto contour = sketch::projectOntoSurface(sketch::activeVolume(h.model().region("body")), circleStroke(25), frontCamera());
  return {contour, sketch::cameraForExtrusion(frontCamera(), contour)};
}

// A U from one contour end to the other, bulging `depthPx` toward screen +y (-1: toward -y).
Stroke uStroke(const Vec2& a, const Vec2& b, double depthPx, int n = 40) {
  std::vector<Vec2> p;
  for (int i = 0; i <= n; ++i) {
    const double t = double(i) / n;
    const Vec2 base = a + t * (b - a);
    p.push_back(base + Vec2(0, depthPx * std::sin(M_PI * t)));
  }
  return Stroke(p);
}

// Deactivates the left half of the ball: a vertical line through the center with a corner
// turning left at its top. Returns the camera facing the exposed face (x = 0).
geometry::Camera deactivateLeftHalf(History& h) {
  std::vector<Vec2> pts;
  for (int y = 390; y >= 40; y -= 10) pts.emplace_back(200, y);
  for (int x = 190; x >= 150; x -= 10) pts.emplace_back(x, 40);
  h.apply(Operation{"deactivate", {Stroke(pts)}, frontCamera(), {}});
  return sketch::cameraFacingCut(frontCamera(), Stroke({pts.front(), Vec2(200, 40)}), 1);
}

}  // namespace

TEST(Extrude, ContourProjectsOntoTheSurfaceAndRotationShowsItEdgeOn) {
  History h = ball();
  auto [contour, cam2] = frontContour(h);
  EXPECT_NEAR(contour.center.z(), 0.48, 0.03);
  EXPECT_GT(contour.normal.z(), 0.95);
  EXPECT_NEAR(contour.majorHalf, 0.125, 0.02);
  // Edge-on: the contour is perpendicular to the screen, its normal points up the screen.
  EXPECT_NEAR(std::abs(cam2.forward().dot(contour.normal)), 0.0, 1e-9);
  const Vec3 c = cam2.project(contour.center), up = cam2.project(contour.center + 0.1 * contour.normal);
  EXPECT_LT(up.y(), c.y() - 5);
  auto [a, b] = sketch::contourEnds(cam2, contour);
  EXPECT_NEAR((a - b).norm(), 50.0, 8.0);
  EXPECT_TRUE(sketch::isExtrusionStroke(cam2, contour, uStroke(a, b, -60)));
  EXPECT_FALSE(sketch::isExtrusionStroke(cam2, contour, Stroke({a, a + Vec2(0, -150)})));
  EXPECT_THROW(sketch::projectOntoSurface(sketch::activeVolume(h.model().region("body")), circleStroke(20, 30, 30), frontCamera()), Error);
  // A camera whose eye is its target casts rays without a direction: the contour misses (the
  // replay fuzzing found the ray march never ending there).
  geometry::Camera blind = frontCamera();
  blind.eye = blind.target;
  EXPECT_THROW(sketch::projectOntoSurface(sketch::activeVolume(h.model().region("body")), circleStroke(40), blind), Error);
}

TEST(Extrude, OutwardAddsAProtuberance) {
  History h = ball();
  const double before = volumeOf(h);
  auto [contour, cam2] = frontContour(h);
  auto [a, b] = sketch::contourEnds(cam2, contour);
  h.apply(Operation{"extrude", {circleStroke(25), uStroke(a, b, -80)}, frontCamera(), {}});
  EXPECT_GT(volumeOf(h), before * 1.01);
  EXPECT_TRUE(topo(h).watertight());
  EXPECT_EQ(topo(h).genus(), 0);
  EXPECT_GT(body(h).bounds().hi.z(), 0.6);  // it sticks out of the front
}

TEST(Extrude, ShortInwardStrokeMakesADent) {
  History h = ball();
  const double before = volumeOf(h);
  auto [contour, cam2] = frontContour(h);
  auto [a, b] = sketch::contourEnds(cam2, contour);
  h.apply(Operation{"extrude", {circleStroke(25), uStroke(a, b, 40)}, frontCamera(), {}});
  EXPECT_LT(volumeOf(h), before * 0.995);
  EXPECT_EQ(topo(h).genus(), 0);
}

TEST(Extrude, InwardStrokeThroughTheSolidMakesAHole) {
  History h = ball();
  auto [contour, cam2] = frontContour(h);
  auto [a, b] = sketch::contourEnds(cam2, contour);
  // Down through the ball (200 px deep) and out of the back.
  std::vector<Vec2> p{a, a + Vec2(0, 260), b + Vec2(0, 260), b};
  h.apply(Operation{"extrude", {circleStroke(25), Stroke(p)}, frontCamera(), {}});
  EXPECT_TRUE(topo(h).watertight());
  EXPECT_EQ(topo(h).genus(), 1);
}

TEST(Extrude, LoopExtrusionOnAnExposedFaceMakesAHollowObject) {
  History h = ball();
  // Look at the exposed face, draw a contour on it, then a loop around its edge-on view.
  const geometry::Camera faceCam = deactivateLeftHalf(h);
  auto contour = sketch::projectOntoSurface(sketch::activeVolume(h.model().region("body")), circleStroke(40), faceCam);
  EXPECT_GT(std::abs(contour.normal.x()), 0.95);  // on the flat face x = 0
  const geometry::Camera loopCam = sketch::cameraForExtrusion(faceCam, contour);
  auto [a, b] = sketch::contourEnds(loopCam, contour);
  const Vec2 mid = 0.5 * (a + b);
  h.apply(Operation{"loop_extrude", {circleStroke(40), circleStroke(0.65 * (a - b).norm(), mid.x(), mid.y())}, faceCam, {}});
  h.apply(Operation{"reactivate", {}, std::nullopt, nlohmann::json::object()});
  // Two closed shells: the ball and the wall of the cavity inside it.
  auto t = topo(h);
  EXPECT_TRUE(t.watertight() && t.oriented());
  EXPECT_EQ(t.components, 2u);
  const std::vector<double> volumes = geometry::componentVolumes(body(h));
  ASSERT_EQ(volumes.size(), 2u);
  EXPECT_GT(-std::min(volumes[0], volumes[1]), 1e-4) << "the cavity wall faces inward";
  EXPECT_GT(std::max(volumes[0], volumes[1]), 0.1);
}

TEST(Extrude, ADentInAnExposedFaceLeavesTheDeactivatedPartWhole) {
  // The case: a dent drawn on the face a deactivation exposed reached through it into
  // the hidden half (5% of its volume). It works as on an outer face: the hidden half stays.
  History h = ball();
  const double whole = volumeOf(h);
  const geometry::Camera faceCam = deactivateLeftHalf(h);
  const double activeBefore = volumeOf(h);
  const double hiddenBefore = whole - activeBefore;
  auto contour = sketch::projectOntoSurface(sketch::activeVolume(h.model().region("body")), circleStroke(40), faceCam);
  const geometry::Camera dentCam = sketch::cameraForExtrusion(faceCam, contour);
  auto [a, b] = sketch::contourEnds(dentCam, contour);
  // 60 px into the body (screen +y in the edge-on view: the contour's normal points up).
  h.apply(Operation{"extrude", {circleStroke(40), uStroke(a, b, 60)}, faceCam, {}});
  const double activeAfter = volumeOf(h);
  EXPECT_LT(activeAfter, activeBefore - 0.005);  // the dent is there
  h.apply(Operation{"reactivate", {}, std::nullopt, nlohmann::json::object()});
  const double hiddenAfter = volumeOf(h) - activeAfter;
  EXPECT_NEAR(hiddenAfter, hiddenBefore, 0.005 * hiddenBefore);
  // Whole again, the dent is a cavity closed by the hidden half's face.
  auto t = topo(h);
  EXPECT_TRUE(t.watertight() && t.oriented());
  EXPECT_EQ(t.components, 2u);
}

TEST(Extrude, ACutWhilePartsAreDeactivatedCutsOnlyTheActivePart) {
  History h = ball();
  const double whole = volumeOf(h);
  // Deactivate the left half, then cut away the top of what is left (a stroke across, right to
  // left: its left is the top of the screen).
  deactivateLeftHalf(h);
  const double activeBefore = volumeOf(h);
  h.apply(Operation{"cut", {Stroke({Vec2(390, 180), Vec2(10, 180)})}, frontCamera(), {}});
  const double activeAfter = volumeOf(h);
  EXPECT_LT(activeAfter, activeBefore * 0.8);
  h.apply(Operation{"reactivate", {}, std::nullopt, nlohmann::json::object()});
  // The hidden half comes back whole: the top was cut from the right half only.
  EXPECT_NEAR(volumeOf(h) - activeAfter, whole - activeBefore, 0.005 * (whole - activeBefore));
}

TEST(Extrude, SweepOfNestedContoursMakesATube) {
  History h = ball();
  auto [contour, cam2] = frontContour(h);
  const Vec3 c = cam2.project(contour.center);
  // Straight through the ball and out of the back.
  const Stroke path({Vec2(c.x(), c.y()), Vec2(c.x(), c.y() + 150), Vec2(c.x(), c.y() + 260)});
  h.apply(Operation{"sweep", {circleStroke(30), circleStroke(16, 200, 200, true), path}, frontCamera(), {}});
  EXPECT_TRUE(topo(h).watertight());
  EXPECT_EQ(topo(h).genus(), 1);
}

TEST(Extrude, BadStrokesChangeNothing) {
  History h = ball();
  const auto before = h.model().digest();
  EXPECT_THROW(h.apply(Operation{"extrude", {circleStroke(25)}, frontCamera(), {}}), Error);
  EXPECT_THROW(h.apply(Operation{"extrude", {circleStroke(20, 20, 20), Stroke({{0, 0}, {5, 5}})}, frontCamera(), {}}), Error);
  EXPECT_THROW(h.apply(Operation{"sweep", {circleStroke(25)}, frontCamera(), {}}), Error);
  EXPECT_EQ(h.model().digest(), before);
}

TEST(Extrude, UndoAfterEverySketchOperationIsBitIdentical) {
  History h = ball();
  std::vector<std::uint64_t> digests{h.model().digest()};
  std::vector<std::uint64_t> volumes;
  auto volumeDigest = [&] {
    Digest d;
    h.model().region("body").volume->digest(d);
    return d.result();
  };
  volumes.push_back(volumeDigest());
  auto [contour, cam2] = frontContour(h);
  auto [a, b] = sketch::contourEnds(cam2, contour);
  const std::vector<Operation> ops{
      Operation{"extrude", {circleStroke(25), uStroke(a, b, -60)}, frontCamera(), {}},
      Operation{"extrude", {circleStroke(20, 150, 230), uStroke(a, b, 30)}, frontCamera(), {}},
      Operation{"sweep", {circleStroke(18, 260, 180), Stroke({Vec2(200, 200), Vec2(200, 120)})}, frontCamera(), {}},
      Operation{"cut", {Stroke({{60, 390}, {60, 10}})}, frontCamera(), {}},
      Operation{"deactivate", {Stroke({{200, 390}, {200, 60}, {195, 60}, {160, 60}})}, frontCamera(), {}},
  };
  for (const auto& op : ops) {
    h.apply(op);
    digests.push_back(h.model().digest());
    volumes.push_back(volumeDigest());
  }
  EXPECT_EQ(volumes[5], volumes[4]);  // deactivation leaves the stored volume as it was
  for (std::size_t i = ops.size(); i > 0; --i) {
    h.undo();
    EXPECT_EQ(h.model().digest(), digests[i - 1]) << ops[i - 1].type;
    EXPECT_EQ(volumeDigest(), volumes[i - 1]) << ops[i - 1].type;
  }
  for (std::size_t i = 0; i < ops.size(); ++i) h.redo();
  EXPECT_EQ(replay(h.document()).digest(), digests.back());
}

TEST(Extrude, SecondStrokeAwayFromTheContourEndsIsASweep) {
  History h = ball();
  const double before = volumeOf(h);
  auto [contour, cam2] = frontContour(h);
  const Vec3 c = cam2.project(contour.center);
  // Starts at the contour's middle, not at its ends: a sweep path going out of the surface.
  const Stroke path({Vec2(c.x(), c.y()), Vec2(c.x() + 40, c.y() - 80), Vec2(c.x() + 60, c.y() - 160)});
  EXPECT_FALSE(sketch::isExtrusionStroke(cam2, contour, path));
  h.apply(Operation{"extrude", {circleStroke(25), path}, frontCamera(), {}});
  EXPECT_GT(volumeOf(h), before * 1.01);
  EXPECT_EQ(topo(h).genus(), 0);
  EXPECT_GT(body(h).bounds().hi.z(), 0.7);
}

namespace cutaway {
namespace {
// A cut across the screen turns the view to look at the face from above or below: the old up
// would be the view direction, so the camera must pick another (a bug seen in Studio).
TEST(CameraFacingCut, HorizontalAndVerticalStrokesGiveValidCameras) {
  geometry::Camera cam = fixtures::frontCamera();
  cam.up = Vec3(0, 1, 0.01).normalized();  // slightly off, as after an animation
  for (const auto& [a, b] : std::vector<std::pair<Vec2, Vec2>>{{{20, 200}, {380, 200}}, {{380, 200}, {20, 200}}, {{200, 20}, {200, 380}}, {{30, 40}, {370, 350}}}) {
    for (int side : {1, -1}) {
      const geometry::Camera c = sketch::cameraFacingCut(cam, geometry::Stroke({a, b}), side);
      EXPECT_NO_THROW(c.validate());
      EXPECT_NEAR(c.forward().dot(c.up), 0.0, 1e-9);
      // The face contains the stroke's direction and the old view direction: the new view is
      // perpendicular to both.
      const Vec3 along = cam.unproject(Vec3(b.x(), b.y(), 0.5)) - cam.unproject(Vec3(a.x(), a.y(), 0.5));
      EXPECT_NEAR(c.forward().dot(along.normalized()), 0.0, 1e-6);
      EXPECT_NEAR(c.forward().dot(cam.forward()), 0.0, 1e-2);
    }
  }
}
}  // namespace
}  // namespace cutaway
