// Studio's logic without a window: stroke capture, what a stroke means in each tool and state,
// undo, files, recovery and the prompts before losing changes.

#include "studio_app.h"

#include <gtest/gtest.h>

#include "cutaway/geometry/mesh_topology.h"
#include "fixtures/mesh_fixtures.h"
#include "studio/studio_test_util.h"

namespace cutaway::studio {
namespace {

using fixtures::circlePoints;
using fixtures::drawStroke;
using fixtures::linePoints;

struct StudioTest : ::testing::Test {
  fixtures::TempDir home;
  StudioApp app{StudioOptions{home.path(), 640, 400}};
  void SetUp() override {
    // The sketch tool at low resolution keeps the tests quick.
    app.setTool(0);
  }
  void finishAnimation() { app.update(app.now() + 10.0); }
  const model::Region& body() { return app.model().region("body"); }
};

TEST_F(StudioTest, ACircleAndCreateMakeASphere) {
  drawStroke(app, circlePoints(320, 200, 90));
  EXPECT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  EXPECT_EQ(app.document().operations.size(), 0u);  // contours wait for a button
  ASSERT_TRUE(app.command("create"));
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  ASSERT_EQ(app.document().operations.size(), 1u);
  EXPECT_EQ(app.document().operations[0].type, "create");
  const auto t = geometry::analyzeTopology(*body().surface);
  EXPECT_TRUE(t.watertight());
  EXPECT_EQ(t.genus(), 0);
  EXPECT_TRUE(app.dirty());
}

}  // namespace
}  // namespace cutaway::studio
namespace cutaway::studio {
TEST(StudioRepro, Big) {
  fixtures::TempDir home;
  StudioApp app{StudioOptions{home.path(), 1280, 800}};
  fixtures::drawStroke(app, fixtures::circlePoints(640, 400, 150));
  app.command("create");
  EXPECT_TRUE(app.errorMessage().empty()) << app.errorMessage();
}
}
