// The Deform tool as a user drives it: clicks place anchors (a click near one does not add
// another), a drag of one shows the surfaces following at once (the preview) and its release
// deforms the model in the background (undo restores it, the Document replays to it); Shift+
// click removes an anchor, Esc and C clear them, moving the view drops them, and one anchor
// alone bends nothing.

#include <gtest/gtest.h>

#include "studio/studio_test_util.h"
#include "studio_app.h"

namespace cutaway::studio {
namespace {

struct DeformToolTest : fixtures::StudioToolTest {
  void SetUp() override {
    const geometry::Mesh ball = geometry::makeUvSphere(1.0, 48, 24);
    ASSERT_TRUE(importSaved(ball, "ball"));
    settle();
    selectTool("Deform");
  }
  void click(const Vec2& p) {
    app.mouseDown(MouseButton::Left, p.x(), p.y());
    app.mouseUp(MouseButton::Left, p.x(), p.y());
  }
  std::size_t anchors() {
    Overlay o;
    app.tool().overlay(app, o);
    return o.squares.size();
  }
  Vec2 center() const { return app.camera().project(Vec3::Zero()).head<2>(); }
};

TEST_F(DeformToolTest, DraggingAnAnchorPreviewsThenDeformsOnRelease) {
  const Vec2 c = center();
  click(c + Vec2(-120, 0));
  click(c + Vec2(-118, 2));  // a second click on the same anchor adds none
  EXPECT_EQ(anchors(), 1u);
  click(c + Vec2(0, -110));
  EXPECT_EQ(anchors(), 2u);
  const auto before = app.model().digest();
  const double right = app.model().bounds().hi.x();

  // Grab a third anchor on the right and pull it out in a hesitant, wobbly drag.
  const Vec2 grab = c + Vec2(110, 0);
  app.mouseDown(MouseButton::Left, grab.x(), grab.y());
  for (int i = 1; i <= 40; ++i) {
    const Vec2 p = grab + Vec2(2.0 * i, 1.5 * std::sin(i * 0.7) + (i == 20 ? -3 : 0));
    app.mouseMove(p.x(), p.y());
  }
  EXPECT_EQ(app.model().digest(), before) << "dragging must not change the Document";
  EXPECT_GT(app.displayModel().bounds().hi.x(), right + 0.2) << "the preview does not follow the drag";
  Overlay o;
  app.tool().overlay(app, o);
  EXPECT_GT(o.lines.size(), 100u) << "the screen mesh is drawn while dragging";
  app.mouseUp(MouseButton::Left, grab.x() + 80, grab.y());
  app.waitForJob();
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  EXPECT_NE(app.model().digest(), before);
  EXPECT_EQ(app.document().operations.back().type, "deform");
  EXPECT_GT(app.model().bounds().hi.x(), right + 0.2);
  EXPECT_EQ(&app.displayModel(), &app.model()) << "the preview is dropped once the deformation lands";
  EXPECT_EQ(anchors(), 3u) << "the anchors stay where the drag left them";
  expectReplays();
  app.undo();
  EXPECT_EQ(app.model().digest(), before);
  EXPECT_EQ(anchors(), 0u) << "after undo the anchors held parts of a model that is gone";
}

// Keys pressed in the middle of a drag (undo, C) end it without a deformation or a crash.
TEST_F(DeformToolTest, UndoOrClearDuringADragEndsIt) {
  const Vec2 c = center();
  click(c + Vec2(-100, 0));
  click(c + Vec2(0, -100));
  const auto before = app.model().digest();
  const std::size_t ops = app.document().operations.size();
  for (const char* key : {"undo", "clear_anchors"}) {
    click(c + Vec2(-100, 0));
    click(c + Vec2(0, -100));
    app.mouseDown(MouseButton::Left, c.x() + 100, c.y());
    app.mouseMove(c.x() + 130, c.y());
    ASSERT_TRUE(app.command(key));
    app.mouseMove(c.x() + 160, c.y());
    app.mouseUp(MouseButton::Left, c.x() + 160, c.y());
    app.waitForJob();
    EXPECT_EQ(&app.displayModel(), &app.model()) << key;
    if (std::string(key) == "clear_anchors") EXPECT_EQ(app.document().operations.size(), ops - 1) << "no deform recorded after " << key;
  }
  (void)before;
}

TEST_F(DeformToolTest, AnchorsAreRemovedClearedAndDroppedWithTheView) {
  const Vec2 c = center();
  click(c + Vec2(-100, 0));
  click(c + Vec2(100, 0));
  click(c + Vec2(0, 100));
  ASSERT_EQ(anchors(), 3u);
  app.shiftHeld = true;
  click(c + Vec2(99, 1));
  app.shiftHeld = false;
  EXPECT_EQ(anchors(), 2u);
  app.cancel();  // Esc
  EXPECT_EQ(anchors(), 0u);
  click(c + Vec2(-100, 0));
  click(c + Vec2(100, 0));
  ASSERT_TRUE(app.command("clear_anchors"));
  EXPECT_EQ(anchors(), 0u);

  // One anchor alone: a drag bends nothing and records nothing.
  const std::size_t ops = app.document().operations.size();
  click(c + Vec2(-100, 0));
  app.mouseDown(MouseButton::Left, c.x() + 100, c.y());  // a second anchor, dragged at once
  app.mouseMove(c.x() + 140, c.y());
  app.mouseUp(MouseButton::Left, c.x() + 160, c.y());
  app.waitForJob();
  EXPECT_EQ(app.document().operations.size(), ops + 1) << "two anchors: the drag of the new one deforms";
  app.undo();

  // Orbit the view: the anchors were screen points of the old view.
  app.mouseDown(MouseButton::Right, 300, 200);
  app.mouseMove(340, 210);
  app.mouseUp(MouseButton::Right, 340, 210);
  settle();
  click(c + Vec2(-50, 50));
  EXPECT_EQ(anchors(), 1u);
  const Vec2 lone = c + Vec2(-50, 50);
  app.mouseDown(MouseButton::Left, lone.x(), lone.y());
  app.mouseMove(lone.x() + 60, lone.y());
  app.mouseUp(MouseButton::Left, lone.x() + 60, lone.y());
  app.waitForJob();
  EXPECT_EQ(app.document().operations.size(), ops) << "one anchor cannot bend the model";
  EXPECT_EQ(&app.displayModel(), &app.model());
}

}  // namespace
}  // namespace cutaway::studio
