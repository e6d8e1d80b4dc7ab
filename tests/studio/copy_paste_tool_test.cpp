// The Copy-paste tool as a user drives it: an imported fence, a wobbly stroke along its
// pickets (the elements found and drawn in alternating colors), a path on the ground and a
// stroke up from its end (the copy previewed at once), a drag of the height handle (the preview
// follows), Enter (one repeat_paste operation that replays); handles saved and loaded, a
// path drawn in the sky refused, Esc starting over.

#include <gtest/gtest.h>

#include "cutaway/repeat/paste.h"
#include "fixtures/repeat_fixtures.h"
#include "studio/studio_test_util.h"
#include "studio_app.h"

namespace cutaway::studio {
namespace {

struct CopyPasteToolTest : fixtures::StudioToolTest {
  void SetUp() override {
    fixtures::FenceSpec spec;
    spec.pickets = 6;
    const geometry::Mesh fence = fixtures::makeFence(spec);
    ASSERT_TRUE(importSaved(fence, "fence"));
    settle();
    // Look at the fence from the front, a little above, so the ground in front of it shows.
    geometry::Camera& c = app.camera();
    c.target = Vec3(2.75, 1.5, 0);
    c.eye = Vec3(2.75, 6, 16);
    selectTool("Copy-paste");
  }
  Vec2 pixel(const Vec3& x) const { return app.camera().project(x).head<2>(); }
  // A hesitant stroke through world points a to b.
  void strokeThrough(const Vec3& a, const Vec3& b, double wobble = 0.03) {
    std::vector<Vec2> pts;
    for (int i = 0; i <= 40; ++i) {
      pts.push_back(pixel(a + (b - a) * (i / 40.0) + Vec3(0, wobble * std::sin(i * 1.3), 0)));
      if (i == 20) pts.push_back(pts.back());
    }
    fixtures::drawStroke(app, pts);
  }
  std::size_t lines() {
    Overlay o;
    app.tool().overlay(app, o);
    return o.lines.size();
  }
};

TEST_F(CopyPasteToolTest, StrokesFindTheElementsDrawTheHandlesAndEnterAddsTheCopy) {
  strokeThrough(Vec3(0, 1.5, 0), Vec3(5.5, 1.5, 0));
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  EXPECT_EQ(lines(), 6u) << "six elements in alternating colors";
  // The path on the ground in front of the fence, then the height up from its first end.
  strokeThrough(Vec3(-1, 0, 4), Vec3(9, 0, 3), 0.0);
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  strokeThrough(Vec3(-1, 0, 4), Vec3(-1, 2.2, 4), 0.0);
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  const model::Model& shown = app.displayModel();
  ASSERT_EQ(shown.size(), 2u) << "the copy is previewed";
  const double tall = shown.regions()[1].surface->bounds().size().y();
  EXPECT_NEAR(tall, 2.2, 0.1);
  const std::size_t before = app.document().operations.size();
  EXPECT_EQ(app.model().size(), 1u) << "nothing recorded before Enter";

  // Drag the red square on top of the vertical handle up: the preview grows.
  const Vec2 top = pixel(Vec3(-1, 2.2, 4));
  app.mouseDown(MouseButton::Left, top.x(), top.y());
  for (int i = 1; i <= 10; ++i) app.mouseMove(top.x(), top.y() - 4 * i);
  app.mouseUp(MouseButton::Left, top.x(), top.y() - 40);
  ASSERT_EQ(app.displayModel().size(), 2u);
  EXPECT_GT(app.displayModel().regions()[1].surface->bounds().size().y(), tall + 0.2);
  EXPECT_EQ(app.document().operations.size(), before) << "the drag is not a stroke";

  ASSERT_TRUE(app.command("apply_paste"));
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  EXPECT_EQ(app.document().operations.back().type, "repeat_paste");
  ASSERT_EQ(app.model().size(), 2u);
  expectReplays();

  // The handles stay: save them, start over, load them: the next stroke pastes along them.
  auto controls = app.tool().controls(app);
  findControl<ToolControl::FilePath>(controls, "Save handles")->set(home / "handles.json");
  EXPECT_TRUE(std::filesystem::exists(home / "handles.json"));
  app.undo();
  EXPECT_EQ(app.model().size(), 1u);
  controls = app.tool().controls(app);
  findControl<ToolControl::FilePath>(controls, "Load handles")->set(home / "handles.json");
  ASSERT_TRUE(app.command("no_repetition"));
  EXPECT_EQ(app.displayModel().size(), 2u) << "pasted along the loaded handles";
  app.cancel();
  EXPECT_EQ(&app.displayModel(), &app.model());
}

TEST_F(CopyPasteToolTest, APathInTheSkyIsRefusedAndChangesNothing) {
  const auto digest = app.model().digest();
  ASSERT_TRUE(app.command("no_repetition"));
  fixtures::drawStroke(app, fixtures::linePoints(Vec2(20, 10), Vec2(600, 12)));  // above the horizon
  fixtures::drawStroke(app, fixtures::linePoints(Vec2(30, 200), Vec2(30, 100)));
  EXPECT_FALSE(app.errorMessage().empty());
  EXPECT_EQ(app.model().digest(), digest);
  EXPECT_EQ(&app.displayModel(), &app.model());
}

}  // namespace
}  // namespace cutaway::studio
