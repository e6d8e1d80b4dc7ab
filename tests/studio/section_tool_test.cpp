// The Section tool as a user drives it: voxelize an imported ball, split it with a straight
// stroke (the view turns to the section), divide it by strokes on the section; what Studio
// records replays to the same model.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/model/document.h"
#include "cutaway/section/distance_cache.h"
#include "fixtures/mesh_fixtures.h"
#include "studio/studio_test_util.h"
#include "studio_app.h"

namespace cutaway::studio {
namespace {

using fixtures::circlePoints;
using fixtures::drawStroke;
using fixtures::linePoints;

struct SectionToolTest : fixtures::StudioToolTest {
  void selectSection() { selectTool("Section"); }
  void importBall() {
    const geometry::Mesh ball = geometry::makeUvSphere(1.0, 64, 32);
    ASSERT_TRUE(importSaved(ball, "ball"));
    settle();
    app.frame();
    settle();
  }
};

TEST_F(SectionToolTest, VoxelizeSplitAndDivideAPeach) {
  importBall();
  selectSection();
  EXPECT_NE(app.tool().hint(app).find("Voxelize"), std::string::npos);
  auto controls = app.tool().controls(app);
  findControl<ToolControl::IntSlider>(controls, "Resolution")->set(64);
  ASSERT_TRUE(app.command("voxelize"));
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  const std::string name = app.model().regions().front().name;
  ASSERT_TRUE(app.model().region(name).volume);
  // A hesitant, slightly wobbly vertical line through the middle splits.
  std::vector<Vec2> line = linePoints(Vec2(322, 20), Vec2(318, 380), 40);
  for (std::size_t i = 0; i < line.size(); ++i) line[i].x() += (i % 3 == 0 ? 2.0 : -1.0);
  drawStroke(app, line);
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  EXPECT_EQ(app.document().operations.back().type, "split");
  EXPECT_TRUE(app.animating());
  settle();
  // The split started the region's distance field in the background: the divide finds it.
  bool prepared = false;
  section::cachedSignedDistance(*app.model().region(name).volume, &prepared);
  EXPECT_TRUE(prepared);
  // Now the view faces the section (the removed side is screen-left of the downward stroke).
  EXPECT_NEAR(std::abs(app.camera().forward().x()), 1.0, 1e-3);  // the line leaned a little
  // A circle in the middle of the section: an offset of the boundary.
  const Vec3 c = app.camera().project(Vec3::Zero());
  drawStroke(app, circlePoints(c.x(), c.y(), 60));
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  EXPECT_EQ(app.document().operations.back().type, "divide");
  EXPECT_NE(app.statusLine().find("offset"), std::string::npos) << app.statusLine();
  // The class the stroke was taken as is recorded in the operation (replays the same).
  EXPECT_EQ(app.document().operations.back().params.value("kind", ""), "offset");
  EXPECT_EQ(app.model().size(), 2u);
  // An open stroke across the outer part, with Shift: swept straight through.
  app.shiftHeld = true;
  const Vec3 a = app.camera().project(Vec3(0, -0.5, 1.6)), b = app.camera().project(Vec3(0, -0.5, -1.6));
  drawStroke(app, linePoints(a.head<2>(), b.head<2>(), 40));
  app.shiftHeld = false;
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  EXPECT_NE(app.statusLine().find("straight"), std::string::npos) << app.statusLine();
  EXPECT_EQ(app.document().operations.back().params.value("sweep", false), true);
  EXPECT_EQ(app.model().size(), 3u);
  for (const auto& r : app.model().regions()) EXPECT_TRUE(geometry::analyzeTopology(*r.surface).watertight()) << r.name;
  expectReplays();
  // A stroke outside every region: a message, nothing changed.
  const auto before = app.model().digest();
  drawStroke(app, circlePoints(20, 20, 10));
  EXPECT_FALSE(app.errorMessage().empty());
  EXPECT_EQ(app.model().digest(), before);
  app.clearError();
  // Undo takes back the last division.
  app.undo();
  EXPECT_EQ(app.model().size(), 2u);
  // A region's color is set when the picker is let go: one undoable step per edit.
  auto regionControls = app.tool().controls(app);
  ToolControl::ColorEdit* color = nullptr;
  for (auto& c : regionControls)
    if (auto* e = std::get_if<ToolControl::ColorEdit>(&c.kind)) color = e;
  ASSERT_NE(color, nullptr);
  EXPECT_TRUE(color->onRelease);
  const std::size_t ops = app.document().operations.size();
  color->set(Color{0.9f, 0.2f, 0.1f, 1});
  EXPECT_EQ(app.document().operations.size(), ops + 1);
  EXPECT_EQ(app.document().operations.back().type, "set_material");
  // Whole model (W): the hidden side comes back, the divisions stay, the next line splits.
  ASSERT_TRUE(app.command("whole"));
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  EXPECT_EQ(app.document().operations.back().type, "unsplit");
  EXPECT_EQ(app.model().size(), 2u);
  for (const auto& r : app.model().regions()) EXPECT_TRUE(r.deactivatedParts.empty()) << r.name;
  EXPECT_NE(app.tool().hint(app).find("straight line"), std::string::npos) << app.tool().hint(app);
  expectReplays();
}

TEST_F(SectionToolTest, ACurvedSplitStrokeOnlyExplains) {
  importBall();
  selectSection();
  ASSERT_TRUE(app.command("voxelize"));
  const std::size_t ops = app.document().operations.size();
  drawStroke(app, {Vec2(320, 20), Vec2(420, 200), Vec2(320, 380)});
  EXPECT_EQ(app.document().operations.size(), ops);
  EXPECT_NE(app.statusLine().find("not straight"), std::string::npos) << app.statusLine();
}

}  // namespace
}  // namespace cutaway::studio
