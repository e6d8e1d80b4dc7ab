// The sketch tool as a user drives it: what each stroke and button does, and that what Studio
// records replays to the same model.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/geometry/primitives.h"
#include "cutaway/model/document.h"
#include "cutaway/sketch/extrude.h"
#include "cutaway/sketch/sketch_volume.h"
#include "fixtures/mesh_fixtures.h"
#include "fixtures/sketch_fixtures.h"
#include "studio/studio_test_util.h"
#include "studio_app.h"

namespace cutaway::studio {
namespace {

using fixtures::circlePoints;
using fixtures::drawStroke;
using fixtures::linePoints;

struct SketchToolTest : fixtures::StudioToolTest {
  const model::Region& body() { return app.model().region("body"); }
  long genus() { return geometry::analyzeTopology(*body().surface).genus(); }
  std::string lastOp() { return app.document().operations.back().type; }
  void sphere(double r = 110) {
    drawStroke(app, circlePoints(320, 200, r));
    ASSERT_TRUE(app.command("create"));
    ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  }
};

TEST_F(SketchToolTest, NestedContoursAndCreateMakeATorus) {
  drawStroke(app, circlePoints(320, 200, 120));
  drawStroke(app, circlePoints(320, 200, 45));
  EXPECT_NE(app.statusLine().find("2 contour"), std::string::npos) << app.statusLine();
  app.command("create");
  ASSERT_EQ(app.document().operations.size(), 1u);
  EXPECT_EQ(app.document().operations[0].strokes.size(), 2u);
  EXPECT_EQ(genus(), 1);
  expectReplays();
}

TEST_F(SketchToolTest, CirclesDrawnPastTheirStartCreateAndAFigureEightIsMarkedWhereItCrosses) {
  // Past the start by 40 px and backing up, as hands close circles.
  drawStroke(app, fixtures::handDrawnCircle(110, 40, 5, 12, 320, 200));
  ASSERT_TRUE(app.command("create"));
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  EXPECT_EQ(genus(), 0);
  app.undo();
  // A figure eight: refused, saying so, with its crossing marked on screen.
  drawStroke(app, fixtures::figureEight(90, 320, 200));
  app.command("create");
  EXPECT_NE(app.errorMessage().find("crosses itself at pixel (320, 200)"), std::string::npos) << app.errorMessage();
  EXPECT_NE(app.errorMessage().find("Nothing was changed."), std::string::npos);
  ASSERT_TRUE(app.errorMark().has_value());
  EXPECT_LT((*app.errorMark() - Vec2(320, 200)).norm(), 3.0);
  EXPECT_EQ(app.model().find("body"), std::nullopt);
  // A refusal that names no place takes the mark away.
  app.clearError();
  app.cancel();
  app.command("create");
  EXPECT_FALSE(app.errorMessage().empty());
  EXPECT_FALSE(app.errorMark().has_value());
  // The mark goes with the next stroke.
  app.clearError();
  drawStroke(app, fixtures::figureEight(90, 320, 200));
  app.command("create");
  ASSERT_TRUE(app.errorMark().has_value());
  app.clearError();
  drawStroke(app, circlePoints(320, 200, 100));
  EXPECT_FALSE(app.errorMark().has_value());
}

TEST_F(SketchToolTest, ATinyScribbleIsIgnoredWithANote) {
  drawStroke(app, {{300, 200}, {305, 203}, {302, 207}, {307, 204}, {301, 201}});
  EXPECT_NE(app.statusLine().find("ignored"), std::string::npos) << app.statusLine();
  EXPECT_TRUE(app.errorMessage().empty());
  app.command("create");  // nothing to create from
  EXPECT_TRUE(app.document().operations.empty());
}

TEST_F(SketchToolTest, EscDropsThePendingContoursAndCreateThenRefuses) {
  drawStroke(app, circlePoints(320, 200, 100));
  app.cancel();
  app.command("create");
  EXPECT_FALSE(app.errorMessage().empty());
  EXPECT_TRUE(app.document().operations.empty());
}

TEST_F(SketchToolTest, EscDuringAStrokeCancelsOnlyTheStroke) {
  app.mouseDown(MouseButton::Left, 300, 100);
  app.mouseMove(310, 120);
  app.mouseMove(330, 150);
  app.cancel();
  EXPECT_TRUE(app.liveStroke().empty());
  app.mouseUp(MouseButton::Left, 330, 150);
  app.command("create");
  EXPECT_TRUE(app.document().operations.empty());
}

TEST_F(SketchToolTest, RotatingTheViewDropsContoursDrawnInTheOldView) {
  drawStroke(app, circlePoints(320, 200, 100));
  app.mouseDown(MouseButton::Right, 100, 100);
  app.mouseMove(160, 100);
  app.mouseUp(MouseButton::Right, 160, 100);
  app.command("create");
  EXPECT_FALSE(app.errorMessage().empty());
  EXPECT_TRUE(app.document().operations.empty());
}

TEST_F(SketchToolTest, AnOpenStrokeOnAnEmptyCanvasOnlyExplains) {
  drawStroke(app, linePoints({100, 100}, {400, 300}));
  EXPECT_TRUE(app.document().operations.empty());
  EXPECT_TRUE(app.errorMessage().empty());
  EXPECT_NE(app.statusLine().find("Close"), std::string::npos);
}

TEST_F(SketchToolTest, AStrokeAcrossCutsAndTurnsTheCutFaceToTheViewer) {
  sphere();
  const geometry::Camera before = app.camera();
  const auto stroke = linePoints({380, 20}, {380, 380});
  drawStroke(app, stroke);
  ASSERT_EQ(lastOp(), "cut") << app.errorMessage();
  EXPECT_TRUE(app.animating());
  settle();
  const geometry::Camera expected = sketch::cameraFacingCut(before, app.document().operations.back().strokes[0], 1);
  EXPECT_TRUE(app.camera().eye.isApprox(expected.eye, 1e-9));
  EXPECT_TRUE(geometry::analyzeTopology(*body().surface).watertight());
  expectReplays();
}

TEST_F(SketchToolTest, ACorneredStrokeDeactivatesAndDrawsTheHiddenPartDashed) {
  sphere();
  drawStroke(app, [] {
    auto p = linePoints({150, 200}, {480, 200});
    auto tail = linePoints({480, 200}, {480, 240}, 6);
    p.insert(p.end(), tail.begin() + 1, tail.end());
    return p;
  }());
  ASSERT_EQ(lastOp(), "deactivate") << app.errorMessage();
  EXPECT_EQ(body().deactivatedParts.size(), 1u);
  EXPECT_TRUE(body().derived.get<model::GhostSurface>()) << "no whole-solid surface for the broken silhouettes";
  settle();
  EXPECT_NO_THROW(app.camera().validate());
  app.command("reactivate");
  EXPECT_EQ(lastOp(), "reactivate");
  EXPECT_TRUE(body().deactivatedParts.empty());
  expectReplays();
}

TEST_F(SketchToolTest, ExtrusionRotatesThenTheSilhouetteAddsAProtuberance) {
  sphere();
  const double volumeBefore = geometry::signedVolume(*body().surface);
  drawStroke(app, circlePoints(320, 200, 35));
  app.command("extrude_sweep");
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  EXPECT_TRUE(app.animating());
  settle();
  // The ends of the edge-on contour, as the overlay marks them.
  const auto surfaceContour = sketch::projectOntoSurface(sketch::activeVolume(body()),
                                                         geometry::Stroke(geometry::Stroke(circlePoints(320, 200, 35)).points(), true),
                                                         app.document().operations.back().camera.value());
  const auto [a, b] = sketch::contourEnds(app.camera(), surfaceContour);
  // An arch above the contour, outside the body.
  std::vector<Vec2> arch;
  for (int i = 0; i <= 30; ++i) {
    const double t = double(i) / 30;
    arch.push_back(a + (b - a) * t + Vec2(0, -80 * std::sin(M_PI * t)));
  }
  drawStroke(app, arch);
  ASSERT_EQ(app.document().operations.size(), 2u) << app.errorMessage();
  EXPECT_EQ(lastOp(), "extrude");
  const auto& op = app.document().operations.back();
  EXPECT_EQ(op.strokes.size(), 2u);
  EXPECT_EQ(op.params.at("second_camera").get<geometry::Camera>(), app.camera());
  EXPECT_GT(geometry::signedVolume(*body().surface), volumeBefore * 1.01);
  expectReplays();
}

TEST_F(SketchToolTest, NestedPairSweptThroughTheBodyMakesATube) {
  sphere(80);  // 160 px deep once turned edge-on: the path below leaves through the far side
  drawStroke(app, circlePoints(320, 200, 32));
  drawStroke(app, circlePoints(320, 200, 16));
  app.command("extrude_sweep");
  settle();
  const Vec3 c = app.camera().project(app.camera().target);
  drawStroke(app, linePoints({c.x(), c.y() - 10}, {c.x(), 395}));
  ASSERT_EQ(lastOp(), "sweep") << app.errorMessage();
  EXPECT_EQ(genus(), 1);
  expectReplays();
}

TEST_F(SketchToolTest, DeactivateThenALoopAroundAContourMakesAHollowSphere) {
  // owada2003 Figure 4: deactivate half, draw a contour on the exposed face, loop around it.
  sphere();
  auto stroke = linePoints({320, 10}, {320, 390});
  const auto tail = linePoints({320, 390}, {350, 390}, 6);
  stroke.insert(stroke.end(), tail.begin() + 1, tail.end());
  drawStroke(app, stroke);
  ASSERT_EQ(lastOp(), "deactivate") << app.errorMessage();
  settle();
  const Vec3 face = app.camera().project(app.camera().target);
  drawStroke(app, circlePoints(face.x(), face.y(), 35));
  app.command("extrude_sweep");
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  settle();
  const Vec3 c = app.camera().project(app.camera().target);
  drawStroke(app, circlePoints(c.x(), c.y(), 60));
  ASSERT_EQ(lastOp(), "loop_extrude") << app.errorMessage();
  app.command("reactivate");
  std::size_t components = 0;
  geometry::triangleComponents(*body().surface, &components);
  EXPECT_EQ(components, 2u) << "a hollow sphere has an outer and an inner surface";
  // The cavity is out of sight now: the status line says it is there and how to see it.
  EXPECT_NE(app.statusLine().find("a closed cavity of"), std::string::npos) << app.statusLine();
  EXPECT_NE(app.statusLine().find("Alt+Z"), std::string::npos) << app.statusLine();
  app.command("xray");
  EXPECT_TRUE(app.xray);
  EXPECT_TRUE(geometry::analyzeTopology(*body().surface).watertight());
  expectReplays();
  // An operation that makes no cavity says nothing of one.
  ASSERT_TRUE(app.apply(model::Operation{"rename_region", {}, std::nullopt, {{"region", "body"}, {"name", "shell"}}}));
  EXPECT_EQ(app.statusLine().find("cavity"), std::string::npos) << app.statusLine();
}

TEST_F(SketchToolTest, AnImportedMeshIsVoxelizedAndThenSketchedOn) {
  // #17 item 13: Extrusion/Sweep on an imported closed mesh said "Create one first". Now the
  // mesh becomes a volume (voxelize_region, recorded) and the loop extrusion hollows it.
  ASSERT_TRUE(importSaved(geometry::makeUvSphere(1.0, 64, 32), "ball"));
  app.frame();
  settle();
  const Vec3 c = app.camera().project(Vec3::Zero());
  drawStroke(app, circlePoints(c.x(), c.y(), 35));
  ASSERT_TRUE(app.command("extrude_sweep"));
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  ASSERT_EQ(lastOp(), "voxelize_region");
  EXPECT_EQ(app.document().operations.back().params.at("region"), "ball");
  const double voxelized = geometry::signedVolume(*app.model().region("ball").surface);
  EXPECT_NEAR(voxelized, 4.0 / 3.0 * M_PI, 0.05 * 4.0 / 3.0 * M_PI) << "the ball's volume, voxelized";
  settle();
  const Vec3 m = app.camera().project(app.camera().target);
  drawStroke(app, circlePoints(m.x(), m.y(), 70));
  ASSERT_EQ(lastOp(), "loop_extrude") << app.errorMessage();
  EXPECT_EQ(app.document().operations.back().params.at("region"), "ball");
  const geometry::Mesh& ball = *app.model().region("ball").surface;
  EXPECT_LT(geometry::signedVolume(ball), 0.97 * voxelized) << "the loop extrusion took material out";
  EXPECT_TRUE(geometry::analyzeTopology(ball).watertight());
  EXPECT_EQ(app.model().find("body"), std::nullopt) << "no second solid";
  expectReplays();
}

TEST_F(SketchToolTest, AFailedOperationShowsAMessageAndChangesNothing) {
  sphere();
  const std::uint64_t before = app.model().digest();
  drawStroke(app, circlePoints(40, 40, 20));  // off the model
  app.command("extrude_sweep");
  EXPECT_FALSE(app.errorMessage().empty());
  EXPECT_EQ(app.model().digest(), before);
  EXPECT_EQ(app.document().operations.size(), 1u);
}

TEST_F(SketchToolTest, UndoAndRedoStepThroughTheOperations) {
  sphere();
  const std::uint64_t one = app.model().digest();
  drawStroke(app, linePoints({380, 20}, {380, 380}));
  const std::uint64_t two = app.model().digest();
  ASSERT_NE(one, two);
  app.command("undo");
  EXPECT_EQ(app.model().digest(), one);
  app.command("redo");
  EXPECT_EQ(app.model().digest(), two);
  app.command("undo");
  app.command("undo");
  EXPECT_TRUE(app.model().empty());
  EXPECT_FALSE(app.dirty());
}

}  // namespace
}  // namespace cutaway::studio
