// The cut explorer: planes from the gizmo and from strokes, the live preview, several planes,
// and the cut recorded in the Document.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cutaway/cut/plane_cut.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/geometry/primitives.h"
#include "cutaway/io/image.h"
#include "cutaway/io/mesh_io.h"
#include "cutaway/model/document.h"
#include "fixtures/mesh_fixtures.h"
#include "studio/studio_test_util.h"
#include "studio_app.h"

namespace cutaway::studio {
namespace {

using fixtures::drawStroke;
using fixtures::linePoints;

struct CutExplorerTest : ::testing::Test {
  fixtures::TempDir home;
  StudioApp app{StudioOptions{home.path(), 800, 600}};
  void SetUp() override {
    ASSERT_TRUE(fixtures::importBallInBall(app, home.path(), 64));
    app.setTool(1);
    ASSERT_EQ(app.tool().name(), "Cut explorer");
  }
  const model::Region& shown(const std::string& name) { return app.displayModel().region(name); }
  // The plane of the preview's cap: fit from the outer solid's cap triangles (group 2).
  double capOffsetAlong(const Vec3& n) {
    const geometry::Mesh& m = *shown("outer").surface;
    double sum = 0;
    int k = 0;
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
      if (m.groups[t] == cut::kGroupCap)
        for (int c = 0; c < 3; ++c) sum += n.dot(m.positions[m.triangles[t][c]]), ++k;
    return k ? sum / k : NAN;
  }
};

TEST_F(CutExplorerTest, ThePreviewCutsThroughTheMiddleWithAFilledInnerSection) {
  ASSERT_NE(&app.displayModel(), &app.model()) << "no live preview";
  const auto t = geometry::analyzeTopology(*shown("outer").surface);
  EXPECT_TRUE(t.watertight());
  EXPECT_TRUE(t.oriented());
  // Half a ball with a ball-shaped hole half cut: volume (2/3) pi (1 - 0.35^3), to meshing accuracy.
  EXPECT_NEAR(geometry::signedVolume(*shown("outer").surface), 2.0 / 3.0 * M_PI * (1 - std::pow(0.35, 3)), 0.03);
  EXPECT_TRUE(shown("inner").visible) << "filled inner structures show their own section";
  EXPECT_TRUE(app.document().operations.size() == 2u) << "exploring records nothing";
}

TEST_F(CutExplorerTest, DraggingTheRoundHandleMovesThePlaneAlongItsNormal) {
  const geometry::Camera& cam = app.camera();
  const Vec2 center = cam.project(Vec3::Zero()).head<2>();
  ASSERT_TRUE(app.tool().pointerDown(app, center)) << "the handle sits at the model's center";
  app.tool().pointerUp(app, center);
  // The normal's screen direction: drag 60 px along it.
  const auto nJson = [&] {
    model::Operation op;
    app.command("apply_cut");
    op = app.document().operations.back();
    app.undo();
    app.setTool(1);
    return op.params.at("planes")[0];
  }();
  const Vec3 n(nJson[0].get<double>(), nJson[1].get<double>(), nJson[2].get<double>());
  EXPECT_NEAR(nJson[3].get<double>(), 0.0, 1e-9);
  const Vec2 s = cam.project(n).head<2>() - center;  // pixels per world unit along n
  const Vec2 to = center + 60.0 * s.normalized();
  app.mouseDown(MouseButton::Left, center.x(), center.y());
  app.mouseMove(to.x(), to.y());
  app.mouseUp(MouseButton::Left, to.x(), to.y());
  EXPECT_TRUE(app.liveStroke().empty()) << "a handle drag is not a stroke";
  const double moved = 60.0 / s.norm();
  EXPECT_NEAR(capOffsetAlong(n), moved, 1e-6);
}

TEST_F(CutExplorerTest, AStrokeAcrossPlacesThePlaneAndRemovesItsLeftSide) {
  const geometry::Camera& cam = app.camera();
  const Vec2 c = cam.project(Vec3::Zero()).head<2>();
  // Far from the handles: a stroke, top to bottom, 40 px right of the center.
  drawStroke(app, linePoints({c.x() + 40, 20}, {c.x() + 40, 580}));
  app.command("apply_cut");
  const auto& p = app.document().operations.back().params.at("planes")[0];
  const cut::Plane plane{Vec3(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()), p[3].get<double>()};
  // Walking down the screen, the left is screen right: the right side is removed.
  const Vec3 right = cam.unproject(Vec3(c.x() + 200, c.y(), cam.project(Vec3::Zero()).z()));
  const Vec3 left = cam.unproject(Vec3(c.x() - 200, c.y(), cam.project(Vec3::Zero()).z()));
  EXPECT_GT(plane.distance(right), 0);
  EXPECT_LT(plane.distance(left), 0);
  // The plane contains the viewing direction through the stroke.
  EXPECT_NEAR(plane.normal.normalized().dot(cam.ray(c.x() + 40, c.y()).direction), 0.0, 1e-9);
}

TEST_F(CutExplorerTest, UpToThreePlanesMakeWedgesAndOctants) {
  const double one = geometry::signedVolume(*shown("outer").surface);
  app.command("add_plane");
  const double two = geometry::signedVolume(*shown("outer").surface);
  app.command("add_plane");
  EXPECT_TRUE(app.errorMessage().empty());
  app.command("add_plane");
  EXPECT_FALSE(app.errorMessage().empty()) << "a fourth plane is refused";
  app.clearError();
  // Removing the intersection of more half-spaces keeps more material.
  EXPECT_GT(two, one);
  EXPECT_TRUE(geometry::analyzeTopology(*shown("outer").surface).watertight());
  app.command("remove_plane");
  app.command("remove_plane");
  EXPECT_NEAR(geometry::signedVolume(*shown("outer").surface), one, 1e-9);
}

TEST_F(CutExplorerTest, TurningTheArrowTipTurnsTheNormal) {
  const geometry::Camera& cam = app.camera();
  app.command("apply_cut");
  const auto p0 = app.document().operations.back().params.at("planes")[0];
  app.undo();
  app.setTool(1);
  const Vec3 n0(p0[0].get<double>(), p0[1].get<double>(), p0[2].get<double>());
  const geometry::Box3 box = app.model().bounds();
  const double size = (box.hi - box.lo).norm();
  const Vec2 tip = cam.project(n0 * 0.3 * size).head<2>();
  ASSERT_TRUE(app.tool().pointerDown(app, tip));
  app.tool().pointerUp(app, tip + Vec2(0, -80));
  app.command("apply_cut");
  const auto p1 = app.document().operations.back().params.at("planes")[0];
  const Vec3 n1(p1[0].get<double>(), p1[1].get<double>(), p1[2].get<double>());
  EXPECT_LT(n0.dot(n1), 0.99) << "the normal did not turn";
  EXPECT_GT(n1.dot(cam.up), n0.dot(cam.up)) << "dragging the tip up turns the normal up";
  EXPECT_NEAR(p1[3].get<double>(), 0.0, 1e-9) << "the plane still passes through the center";
}

TEST_F(CutExplorerTest, ApplyRecordsAPlaneCutThatReplaysAndUndoes) {
  const std::uint64_t whole = app.model().digest();
  const std::uint64_t preview = app.displayModel().digest();
  app.command("apply_cut");
  ASSERT_EQ(app.document().operations.back().type, "plane_cut");
  EXPECT_EQ(app.model().digest(), preview);
  EXPECT_EQ(app.toolIndex(), 0u) << "back to sketching after applying";
  EXPECT_EQ(model::replay(app.document()).digest(), preview);
  app.undo();
  EXPECT_EQ(app.model().digest(), whole);
}

TEST_F(CutExplorerTest, ADocumentsCapImagesAreWhatTheExplorerCutsWith) {
  // #17 item 7: a document whose cut has cap images (paths relative to it) showed "(none)" and
  // cut untextured. Now the explorer takes them, and Apply records them again.
  io::Image green(8, 8);
  for (std::size_t i = 0; i < green.rgba.size(); i += 4) green.rgba[i] = 40, green.rgba[i + 1] = 200, green.rgba[i + 2] = 60, green.rgba[i + 3] = 255;
  std::filesystem::create_directories(home / "doc" / "img");
  for (const char* n : {"x.png", "y.png", "z.png"}) std::ofstream(home / "doc" / "img" / n, std::ios::binary) << io::encodePng(green);
  model::Document doc = app.document();
  doc.operations.push_back(
      model::Operation{"plane_cut", {}, std::nullopt, {{"planes", {{1, 0, 0, 0.2}}}, {"cap_images", {"img/x.png", "img/y.png", "img/z.png"}}, {"cap_grid", 64}}});
  doc.save(home / "doc" / "cut.json");
  ASSERT_TRUE(app.open(home / "doc" / "cut.json")) << app.errorMessage();
  app.waitForJob();  // opening replays in the background
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  app.setTool(1);
  const ToolControls controls = app.tool().controls(app);
  const auto x = std::find_if(controls.begin(), controls.end(), [](const ToolControl& c) { return c.label == "x"; });
  ASSERT_NE(x, controls.end());
  EXPECT_EQ(std::get<ToolControl::FilePath>(x->kind).get(), home / "doc" / "img" / "x.png");
  const model::Region& outer = shown("outer");
  EXPECT_TRUE(std::any_of(outer.groupTextures.begin(), outer.groupTextures.end(), [](const auto& t) { return t.image != nullptr; }))
      << "the live cut's cap is textured";
  app.command("apply_cut");
  ASSERT_EQ(app.document().operations.back().type, "plane_cut");
  EXPECT_TRUE(app.document().operations.back().params.contains("cap_images"));
  EXPECT_EQ(app.document().operations.back().params.value("cap_grid", 0), 64);
}

TEST_F(CutExplorerTest, HollowInnerStructuresLeaveHolesInTheCap) {
  model::Operation op;
  op.type = "set_flags";
  op.params = {{"region", "inner"}, {"hollow_when_cut", true}};
  ASSERT_TRUE(app.apply(op));
  EXPECT_FALSE(shown("inner").visible) << "a hollow inner region is only the cavity wall";
  const auto t = geometry::analyzeTopology(*shown("outer").surface);
  EXPECT_TRUE(t.watertight());
}


TEST_F(CutExplorerTest, ABigModelIsDraggedWithTheCapsAloneAndCutWholeOnRelease) {
  const geometry::Camera& cam = app.camera();
  const Vec2 c = cam.project(Vec3::Zero()).head<2>();
  // A small model is cut whole on every drag step.
  app.mouseDown(MouseButton::Left, c.x(), c.y());
  app.mouseMove(c.x() + 10, c.y() + 10);
  EXPECT_TRUE(app.displayClipPlanes().empty());
  EXPECT_FALSE(app.displayModel().find("outer caps").has_value());
  app.mouseUp(MouseButton::Left, c.x() + 10, c.y() + 10);
  // Counted as big: while the handle is held, the surfaces stay whole, clipped by the plane,
  // and only the caps are made, as regions of their own.
  StudioSettings settings = app.settings();
  settings.capsOnlyDragTriangles = 0;
  app.setSettings(settings);
  app.mouseDown(MouseButton::Left, c.x(), c.y());
  app.mouseMove(c.x() + 25, c.y() + 25);
  const model::Model& dragged = app.displayModel();
  ASSERT_EQ(app.displayClipPlanes().size(), 1u);
  ASSERT_TRUE(dragged.find("outer caps").has_value());
  EXPECT_TRUE(dragged.find("inner caps").has_value()) << "the filled inner ball's section";
  EXPECT_EQ(dragged.region("outer").surface, app.model().region("outer").surface) << "not cut while dragged";
  EXPECT_GT(dragged.region("outer caps").surface->triangleCount(), 0u);
  // Released: the full cut, nothing clipped.
  app.mouseUp(MouseButton::Left, c.x() + 25, c.y() + 25);
  const model::Model& rest = app.displayModel();
  EXPECT_TRUE(app.displayClipPlanes().empty());
  EXPECT_FALSE(rest.find("outer caps").has_value());
  EXPECT_NE(rest.region("outer").surface, app.model().region("outer").surface);
  EXPECT_TRUE(geometry::analyzeTopology(*rest.region("outer").surface).watertight());
  // A drag the tool never sees end (another tool took the mouse up) does not stay clipped.
  app.command("reset_planes");  // the handle back at the center
  app.mouseDown(MouseButton::Left, c.x(), c.y());
  app.mouseMove(c.x() + 30, c.y() + 30);
  app.displayModel();  // the frame's preview, which sets the clip planes
  ASSERT_EQ(app.displayClipPlanes().size(), 1u);
  app.setTool(0);
  app.setTool(1);
  app.displayModel();
  EXPECT_TRUE(app.displayClipPlanes().empty());
  EXPECT_FALSE(app.displayModel().find("outer caps").has_value());
}

}  // namespace
}  // namespace cutaway::studio
