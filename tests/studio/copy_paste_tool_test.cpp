// The Copy-paste tool as a user drives it: an imported fence, a wobbly stroke along its
// pickets (the elements found and drawn in alternating colors), a path on the ground and a
// stroke up from its end (the copy previewed at once), a drag of the height handle (the preview
// follows), Enter (one repeat_paste operation that replays); handles saved and loaded, a
// path drawn in the sky refused, Esc starting over. The paper's lasso (only the points inside
// it), the item view (its own camera; the scene's back bit for bit), the lassoed paste that
// replays, a lasso around nothing refused, and Shift + a stroke straightening a bent fence.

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
  // A wobbly loop (the lasso) around the world rectangle's ellipse on the fence's plane z = 0.
  void lassoAround(Vec2 center, Vec2 radii, int n = 60) {
    std::vector<Vec2> pts;
    for (int i = 0; i <= n + 3; ++i) {  // a little past the start, as a hand closes a loop
      const double t = 2 * 3.14159265358979 * i / n;
      pts.push_back(pixel(Vec3(center.x() + radii.x() * std::cos(t) + 0.04 * std::sin(9 * t), center.y() + radii.y() * std::sin(t), 0)));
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

// The paper's flow (Figures 3 to 5): a lasso around four of the six pickets keeps only them;
// the item view shows them alone, framed by their own camera; a stroke there finds their four
// elements; Backspace brings the scene's camera back bit for bit; the path, the height and
// Enter add one repeat_paste holding the lasso, which replays (also after a save and a load).
TEST_F(CopyPasteToolTest, ALassoChoosesThePartTheItemViewShowsItAndThePasteKeepsIt) {
  const geometry::Camera scene = app.camera();
  lassoAround(Vec2(1.75, 1.5), Vec2(2.5, 2.6));
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  // The item view: the lassoed part alone, another camera (orthographic, facing the part).
  ASSERT_NE(&app.displayModel(), &app.model());
  ASSERT_EQ(app.displayModel().size(), 1u);
  const geometry::Mesh& part = *app.displayModel().regions()[0].surface;
  const std::size_t perPicket = fixtures::boxAt(Vec3::Zero(), Vec3::Ones()).triangles.size();
  EXPECT_EQ(part.triangleCount(), 4 * perPicket + 4) << "four whole pickets and the rails' two end faces at the lasso's side";
  for (const Vec3& p : part.positions) EXPECT_LT(p.x(), 3.9) << "nothing beyond the fourth picket";
  EXPECT_FALSE(app.camera() == scene);
  EXPECT_EQ(app.camera().projection, geometry::Projection::Orthographic);
  EXPECT_EQ(app.camera().width, scene.width);
  for (const Vec3& p : part.positions) {  // framed: the whole part inside the view
    const Vec3 q = app.camera().project(p);
    EXPECT_TRUE(q.x() > 0 && q.x() < scene.width && q.y() > 0 && q.y() < scene.height);
  }
  EXPECT_NE(app.statusLine().find("repeated part"), std::string::npos) << app.statusLine();

  // The stroke over the repeated part, in the item view: the four elements.
  strokeThrough(Vec3(-0.2, 1.5, 0), Vec3(3.7, 1.5, 0));
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  EXPECT_EQ(lines(), 4u) << "four elements in alternating colors";
  // Backspace: the scene again, its camera exactly as it was.
  ASSERT_TRUE(app.command("scene_view"));
  EXPECT_TRUE(app.camera() == scene) << "the scene's camera comes back bit for bit";
  EXPECT_EQ(&app.displayModel(), &app.model());

  strokeThrough(Vec3(-1, 0, 4), Vec3(9, 0, 3), 0.0);
  strokeThrough(Vec3(-1, 0, 4), Vec3(-1, 3.0, 4), 0.0);
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  ASSERT_EQ(app.displayModel().size(), 2u) << "the copy is previewed";
  const std::size_t pastedTriangles = app.displayModel().regions()[1].surface->triangleCount();
  ASSERT_TRUE(app.command("apply_paste"));
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  const model::Operation& op = app.document().operations.back();
  EXPECT_EQ(op.type, "repeat_paste");
  EXPECT_TRUE(op.params.contains("roi_polygon"));
  EXPECT_TRUE(op.params.contains("roi_camera"));
  ASSERT_EQ(op.strokes.size(), 1u);
  ASSERT_EQ(app.model().size(), 2u);
  EXPECT_EQ(app.model().regions()[1].surface->triangleCount(), pastedTriangles) << "the region is the preview";
  expectReplays();
  const model::Document back = model::Document::fromJson(app.document().toJson());
  EXPECT_EQ(model::replay(back).digest(), app.model().digest()) << "the Document round trip replays to the same region";
  EXPECT_TRUE(app.camera() == scene);
}

// Backspace before any stroke in the item view drops the lasso; Esc in the item view starts
// over; both bring the scene's camera back. A whole region (A) shows in the item view too.
TEST_F(CopyPasteToolTest, LeavingTheItemViewRestoresTheSceneCamera) {
  const geometry::Camera scene = app.camera();
  lassoAround(Vec2(1.75, 1.5), Vec2(2.5, 2.6));
  ASSERT_FALSE(app.camera() == scene);
  app.cancel();
  EXPECT_TRUE(app.camera() == scene);
  EXPECT_EQ(&app.displayModel(), &app.model());
  ASSERT_TRUE(app.command("whole_region"));
  ASSERT_EQ(app.displayModel().size(), 1u);
  EXPECT_EQ(app.displayModel().regions()[0].surface->triangleCount(), app.model().regions()[0].surface->triangleCount());
  ASSERT_TRUE(app.command("scene_view"));
  EXPECT_TRUE(app.camera() == scene);
  EXPECT_NE(app.statusLine().find("lasso"), std::string::npos) << app.statusLine();
  EXPECT_EQ(app.document().operations.size(), 1u) << "only the import";
}

TEST_F(CopyPasteToolTest, ALassoAroundNothingGivesAMessageAndChangesNothing) {
  const geometry::Camera scene = app.camera();
  const auto digest = app.model().digest();
  std::vector<Vec2> loop;
  for (int i = 0; i <= 40; ++i) loop.push_back(Vec2(60 + 30 * std::cos(i * 0.16), 40 + 25 * std::sin(i * 0.16)));  // in the sky
  fixtures::drawStroke(app, loop);
  EXPECT_NE(app.errorMessage().find("holds no point"), std::string::npos) << app.errorMessage();
  EXPECT_EQ(app.model().digest(), digest);
  EXPECT_TRUE(app.camera() == scene);
  EXPECT_EQ(&app.displayModel(), &app.model());
  EXPECT_EQ(app.document().operations.size(), 1u);
}

// Figure 2: Shift + a stroke along a bent fence's central axis straightens it, one
// repeat_straighten operation (replays; undo brings the bend back); the next lasso works on
// the straightened fence.
TEST(CopyPasteToolStraighten, AShiftStrokeAlongTheAxisStraightensTheSourceAndUndoRestoresIt) {
  struct Fixture : fixtures::StudioToolTest {
    void TestBody() override {}
  } t;
  fixtures::FenceSpec spec;
  spec.pickets = 6;
  const double radius = 5.0;
  ASSERT_TRUE(t.importSaved(fixtures::bendFence(fixtures::makeFence(spec), spec, radius), "bent"));
  t.settle();
  StudioApp& app = t.app;
  app.camera().target = Vec3(2.75, 1.0, 0);
  app.camera().eye = Vec3(2.75, 1.5, 15);
  t.selectTool("Copy-paste");
  const auto bent = app.model().digest();
  // The first picket's lean (its vertices come first): how far its top stands aside of its
  // foot, per unit of height; bent, it leans outward; straightened, it stands upright.
  const std::size_t picketVertices = fixtures::boxAt(Vec3::Zero(), Vec3::Ones()).positions.size();
  auto lean = [&] {
    const geometry::Mesh& m = *app.model().regions()[0].surface;
    Vec2 top = Vec2::Zero(), foot = Vec2::Zero();
    std::vector<Vec3> picket(m.positions.begin(), m.positions.begin() + std::ptrdiff_t(picketVertices));
    double midY = 0;
    for (const Vec3& p : picket) midY += p.y() / double(picket.size());
    int nt = 0, nf = 0;
    for (const Vec3& p : picket) {
      if (p.y() > midY) top += p.head<2>(), ++nt;
      else foot += p.head<2>(), ++nf;
    }
    top /= nt, foot /= nf;
    return std::abs((top - foot).x() / (top - foot).y());
  };
  const double bentLean = lean();
  ASSERT_GT(bentLean, 0.3);
  std::vector<Vec2> axis;
  for (int i = 0; i <= 40; ++i)
    axis.push_back(app.camera().project(fixtures::bendFencePoint(Vec3(-0.1 + 5.7 * i / 40.0, 0.5 * spec.height, 0.1), spec, radius)).head<2>());
  app.shiftHeld = true;
  fixtures::drawStroke(app, axis);
  app.shiftHeld = false;
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  ASSERT_EQ(app.document().operations.size(), 2u);
  const model::Operation& op = app.document().operations.back();
  EXPECT_EQ(op.type, "repeat_straighten");
  EXPECT_EQ(op.strokes.size(), 1u);
  EXPECT_TRUE(op.camera.has_value());
  EXPECT_NE(app.model().digest(), bent);
  EXPECT_LT(lean(), 0.3 * bentLean) << "the first picket stands up (it leant " << bentLean << ")";
  EXPECT_NE(app.statusLine().find("Straightened"), std::string::npos) << app.statusLine();
  t.expectReplays();
  app.undo();
  EXPECT_EQ(app.model().digest(), bent) << "undo brings the bend back";
  app.redo();
  EXPECT_NE(app.model().digest(), bent);
  // A lasso (the item view opens), then a Shift-stroke there: the tool starts over on the new
  // surface, back in the scene (no lasso, split or preview of the old one left).
  const geometry::Camera scene = app.camera();
  std::vector<Vec2> loop;
  for (int i = 0; i <= 63; ++i) {
    const double a = 2 * 3.14159265358979 * i / 60;
    loop.push_back(app.camera().project(Vec3(2.75 + 4.5 * std::cos(a), 1.0 + 3.0 * std::sin(a), 0)).head<2>());
  }
  fixtures::drawStroke(app, loop);
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  ASSERT_NE(app.camera().eye, scene.eye) << "the lasso opens the item view";
  std::vector<Vec2> again;
  for (int i = 0; i <= 40; ++i) again.push_back(app.camera().project(Vec3(-0.1 + 5.7 * i / 40.0, 0.5 * spec.height, 0.1)).head<2>());
  app.shiftHeld = true;
  fixtures::drawStroke(app, again);
  app.shiftHeld = false;
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  EXPECT_EQ(app.document().operations.back().type, "repeat_straighten");
  EXPECT_NE(app.tool().hint(app).find("lasso the part"), std::string::npos) << app.tool().hint(app);
  EXPECT_EQ(app.camera().eye, scene.eye) << "back in the scene";
  EXPECT_EQ(app.camera().target, scene.target);
}

}  // namespace
}  // namespace cutaway::studio
