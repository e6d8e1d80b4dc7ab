// Studio's logic without a window: stroke capture, what a stroke means in each tool and state,
// undo, files, recovery and the prompts before losing changes.

#include "studio_app.h"

#include <gtest/gtest.h>

#include <fstream>

#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/model/document.h"
#include "cutaway/io/mesh_io.h"
#include "cutaway/geometry/primitives.h"
#include "fixtures/mesh_fixtures.h"
#include "studio/studio_test_util.h"

namespace cutaway::studio {
namespace {

using fixtures::circlePoints;
using fixtures::drawStroke;
using fixtures::linePoints;

struct StudioTest : ::testing::Test {
  fixtures::TempDir home;
  StudioApp app{StudioOptions{home.path(), 640, 400, 96, false}};
  void SetUp() override {
    // The sketch tool at low resolution keeps the tests quick.
    app.setTool(0);
  }
  void finishAnimation() { app.update(app.now() + 10.0); }
  const model::Region& body() { return app.model().region("body"); }
};

TEST(StudioBackground, CreateRunsOffTheUiThreadAndSwapsInWhenDone) {
  // #17 item 9: Studio's own setting. The shown model stays as it was while the job runs, the
  // status line says what runs, a stroke waits, and the model swaps in when it is done.
  fixtures::TempDir home;
  StudioApp app{StudioOptions{home.path(), 640, 400, 96}};
  ASSERT_TRUE(app.options().backgroundOperations);
  drawStroke(app, circlePoints(320, 200, 90));
  ASSERT_TRUE(app.command("create"));
  ASSERT_NE(app.job(), nullptr) << "Create runs as a background job";
  EXPECT_EQ(app.job()->label, "Creating");
  EXPECT_EQ(app.statusLine(), "Creating...");
  EXPECT_EQ(app.document().operations.size(), 0u) << "nothing recorded until it is done";
  drawStroke(app, circlePoints(100, 100, 30));  // while busy: refused with a note, not drawn
  app.waitForJob();
  EXPECT_EQ(app.job(), nullptr);
  ASSERT_EQ(app.document().operations.size(), 1u);
  EXPECT_EQ(app.document().operations[0].type, "create");
  EXPECT_EQ(app.document().operations[0].strokes.size(), 1u) << "the stroke drawn while busy is not a contour of it";
  EXPECT_NE(app.model().find("body"), std::nullopt);
  // A refused Create in the background: the message comes when it ends, nothing changes.
  const std::uint64_t before = app.model().digest();
  drawStroke(app, circlePoints(600, 380, 5));  // a scribble, too small
  drawStroke(app, fixtures::figureEight(60, 320, 200));
  app.command("create");
  app.waitForJob();
  EXPECT_NE(app.errorMessage().find("crosses itself"), std::string::npos) << app.errorMessage();
  EXPECT_EQ(app.model().digest(), before);
  EXPECT_EQ(app.document().operations.size(), 1u);
}

TEST(StudioBackground, AnImportedMeshIsVoxelizedThenTheExtrusionGoesOn) {
  // The chained jobs: Extrusion/Sweep on an imported mesh voxelizes it in the background; when
  // that is done the extrusion goes on (the view turns edge-on, waiting for the second stroke).
  fixtures::TempDir home;
  StudioApp app{StudioOptions{home.path(), 640, 400, 96}};
  const geometry::Mesh ball = geometry::makeUvSphere(1.0, 48, 24);
  io::saveMesh(home / "ball.ply", {io::MeshPart{"ball", &ball}});
  ASSERT_TRUE(app.importMesh(home / "ball.ply"));
  app.waitForJob();
  app.frame();
  app.update(app.now() + 10);
  const Vec3 c = app.camera().project(Vec3::Zero());
  drawStroke(app, circlePoints(c.x(), c.y(), 35));
  ASSERT_TRUE(app.command("extrude_sweep"));
  ASSERT_NE(app.job(), nullptr);
  EXPECT_EQ(app.job()->label, "Voxelizing ball");
  EXPECT_TRUE(app.command("new")) << "a command while busy waits (with a note), it does not run";
  EXPECT_NE(app.statusLine().find("waits"), std::string::npos) << app.statusLine();
  app.waitForJob();
  ASSERT_EQ(app.document().operations.size(), 2u) << "New did not run while busy";
  EXPECT_EQ(app.document().operations.back().type, "voxelize_region");
  EXPECT_TRUE(app.animating()) << "the extrusion went on: the view turns the contour edge-on";
  EXPECT_NE(app.statusLine().find("silhouette"), std::string::npos) << app.statusLine();
}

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


TEST_F(StudioTest, SaveAndOpenRoundTripThroughTheDocument) {
  drawStroke(app, circlePoints(320, 200, 90));
  app.command("create");
  const std::uint64_t digest = app.model().digest();
  EXPECT_FALSE(app.save()) << "no name yet";
  EXPECT_TRUE(app.saveAsRequested);
  app.saveAsRequested = false;
  const auto path = home / "round.json";
  ASSERT_TRUE(app.saveAs(path)) << app.errorMessage();
  EXPECT_FALSE(app.dirty());
  EXPECT_FALSE(std::filesystem::exists(app.recoveryPath())) << "a save removes the recovery file";
  EXPECT_TRUE(model::Document::load(path).view.has_value()) << "the view is saved with the document";

  StudioApp other{StudioOptions{home.path(), 640, 400, 96, false}};
  ASSERT_EQ(other.recentFiles().size(), 1u);
  EXPECT_EQ(other.recentFiles()[0], std::filesystem::absolute(path).lexically_normal());
  ASSERT_TRUE(other.open(path));
  other.waitForJob();
  EXPECT_TRUE(other.errorMessage().empty()) << other.errorMessage();
  EXPECT_EQ(other.model().digest(), digest);
  EXPECT_EQ(other.documentPath(), path);
  EXPECT_FALSE(other.dirty());
}

TEST_F(StudioTest, ABrokenFileIsReportedByNameAndNothingChanges) {
  drawStroke(app, circlePoints(320, 200, 90));
  app.command("create");
  const std::uint64_t digest = app.model().digest();
  const auto bad = home / "broken.json";
  std::ofstream(bad) << "{ \"format\": \"cutaway-document\", \"version\": 1, \"operations\": [ {\"op\": 3} ] }";
  EXPECT_FALSE(app.open(bad));
  EXPECT_NE(app.errorMessage().find("broken.json"), std::string::npos) << app.errorMessage();
  EXPECT_EQ(app.model().digest(), digest);
  app.clearError();
  EXPECT_FALSE(app.importMesh(home / "missing.obj"));
  EXPECT_NE(app.errorMessage().find("missing.obj"), std::string::npos);
  EXPECT_EQ(app.model().digest(), digest);
}

TEST_F(StudioTest, EveryChangeIsAutosavedAndOfferedAfterACrash) {
  drawStroke(app, circlePoints(320, 200, 90));
  app.command("create");
  ASSERT_TRUE(std::filesystem::exists(app.recoveryPath()));
  const std::uint64_t digest = app.model().digest();
  // A second session on the same home finds it (the first never shut down: a crash).
  StudioApp next{StudioOptions{home.path(), 640, 400, 96, false}};
  ASSERT_TRUE(next.recoveryOffered());
  next.recover();
  next.waitForJob();
  EXPECT_EQ(next.model().digest(), digest);
  EXPECT_TRUE(next.dirty()) << "recovered work is not saved anywhere yet";
  EXPECT_TRUE(std::filesystem::exists(next.recoveryPath())) << "still unsaved: kept until saved or quit";
  next.shutdown();  // a clean exit (the user answered the unsaved-changes prompt)
  EXPECT_FALSE(std::filesystem::exists(next.recoveryPath()));
  // Declining the offer removes it too.
  drawStroke(app, circlePoints(420, 200, 40));  // the first session goes on working
  app.command("create");
  ASSERT_TRUE(app.dirty());
  ASSERT_TRUE(std::filesystem::exists(app.recoveryPath())) << app.statusLine();
  StudioApp third{StudioOptions{home.path(), 640, 400, 96, false}};
  ASSERT_TRUE(third.recoveryOffered());
  third.discardRecovery();
  EXPECT_FALSE(std::filesystem::exists(third.recoveryPath()));
  EXPECT_TRUE(third.model().empty());
  // Undo back to the saved (empty) state needs no recovery.
  app.undo();
  app.undo();
  EXPECT_FALSE(std::filesystem::exists(app.recoveryPath()));
}

TEST_F(StudioTest, LosingUnsavedChangesAsksFirst) {
  app.requestNew();
  EXPECT_FALSE(app.pendingAction()) << "nothing to lose";
  drawStroke(app, circlePoints(320, 200, 90));
  app.command("create");
  app.requestNew();
  ASSERT_TRUE(app.pendingAction());
  app.resolvePending(StudioApp::Answer::Cancel);
  EXPECT_FALSE(app.model().empty());
  app.requestQuit();
  ASSERT_TRUE(app.pendingAction());
  app.resolvePending(StudioApp::Answer::Save);  // no name yet: Save As first, then quit
  EXPECT_TRUE(app.saveAsRequested);
  EXPECT_TRUE(app.pendingAction());
  EXPECT_FALSE(app.quitRequested());
  app.saveAsRequested = false;
  ASSERT_TRUE(app.saveAs(home / "q.json"));
  app.resolvePending(StudioApp::Answer::Discard);  // what the Save As dialog does next
  EXPECT_TRUE(app.quitRequested());
  StudioApp other{StudioOptions{home.path(), 640, 400, 96, false}};
  drawStroke(other, circlePoints(320, 200, 90));
  other.command("create");
  other.requestNew();
  other.resolvePending(StudioApp::Answer::Discard);
  EXPECT_TRUE(other.model().empty());
}

TEST_F(StudioTest, OpeningALongDocumentCanBeCancelled) {
  drawStroke(app, circlePoints(320, 200, 90));
  app.command("create");
  for (const Vec2 c : {Vec2(420, 200), Vec2(220, 200), Vec2(320, 100)}) {  // bumps out of the sphere
    drawStroke(app, circlePoints(c.x(), c.y(), 40));
    app.command("create");
    ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  }
  ASSERT_TRUE(app.saveAs(home / "long.json"));
  StudioApp other{StudioOptions{home.path(), 640, 400, 96, false}};
  ASSERT_TRUE(other.open(home / "long.json"));
  ASSERT_NE(other.job(), nullptr);
  other.cancelJob();
  other.waitForJob();
  EXPECT_TRUE(other.model().empty()) << "a cancelled open leaves the current document";
  EXPECT_NE(other.statusLine().find("cancelled"), std::string::npos) << other.statusLine();
}

TEST_F(StudioTest, DroppedMeshesImportAtOnceAndADroppedDocumentAsksFirst) {
  drawStroke(app, circlePoints(320, 200, 90));
  app.command("create");
  ASSERT_TRUE(app.exportModel(home / "blob.ply"));
  app.requestOpen(home / "blob.ply");  // what a drop on the window does
  EXPECT_FALSE(app.pendingAction()) << "importing adds to the document; nothing is lost";
  ASSERT_EQ(app.model().size(), 2u);
  EXPECT_EQ(app.document().operations.back().type, "import_mesh");
  ASSERT_TRUE(app.saveAs(home / "two.json"));
  app.requestOpen(home / "blob.ply");  // a third region: unsaved again
  ASSERT_TRUE(app.dirty());
  app.requestOpen(home / "two.json");
  ASSERT_TRUE(app.pendingAction()) << "opening a document would lose the unsaved changes";
  app.resolvePending(StudioApp::Answer::Discard);
  app.waitForJob();
  EXPECT_EQ(app.document().operations.size(), 2u);
  EXPECT_FALSE(app.dirty());
}

TEST_F(StudioTest, ExportWritesWhatIsShown) {
  drawStroke(app, circlePoints(320, 200, 90));
  app.command("create");
  for (const char* ext : {".glb", ".obj", ".ply", ".stl"}) {
    const auto p = home / (std::string("model") + ext);
    ASSERT_TRUE(app.exportModel(p)) << app.errorMessage();
    EXPECT_GT(std::filesystem::file_size(p), 1000u);
  }
  EXPECT_FALSE(app.exportModel(home / "model.xyz"));
  EXPECT_FALSE(app.errorMessage().empty());
}

TEST(StudioBackground, AVolumeExportImportsBackAsOneRegionPerLabel) {
  // Export the sketched body as a label map (.nrrd, with its colors beside it), then import
  // that file: a background job makes a region per label, recorded as import_labels.
  fixtures::TempDir home;
  StudioApp app{StudioOptions{home.path(), 640, 400, 64}};
  drawStroke(app, circlePoints(320, 200, 90));
  app.command("create");
  app.waitForJob();
  ASSERT_EQ(app.model().size(), 1u);
  ASSERT_TRUE(app.exportModel(home / "blob.seg.nrrd")) << app.errorMessage();
  ASSERT_NE(app.job(), nullptr) << "voxelizing runs in the background";
  EXPECT_EQ(app.job()->label, "Exporting blob.seg.nrrd");
  app.waitForJob();
  EXPECT_NE(app.statusLine().find("the colors"), std::string::npos) << app.statusLine();
  EXPECT_TRUE(std::filesystem::exists(home / "blob.rgba.nrrd"));
  const double volume = std::abs(geometry::signedVolume(*app.model().regions()[0].surface));
  ASSERT_TRUE(app.importMesh(home / "blob.seg.nrrd"));
  app.waitForJob();
  app.frame();
  ASSERT_EQ(app.model().size(), 2u) << app.errorMessage();
  EXPECT_EQ(app.document().operations.back().type, "import_labels");
  const auto& back = app.model().regions()[1];
  ASSERT_TRUE(back.surface);
  EXPECT_NEAR(std::abs(geometry::signedVolume(*back.surface)), volume, 0.05 * volume);
  EXPECT_NE(app.statusLine().find("Imported 1 labels"), std::string::npos) << app.statusLine();
}

TEST_F(StudioTest, RightDragOrbitsMiddlePansWheelZooms) {
  const geometry::Camera c0 = app.camera();
  app.mouseDown(MouseButton::Right, 100, 100);
  app.mouseMove(150, 100);
  app.mouseUp(MouseButton::Right, 150, 100);
  EXPECT_FALSE(app.camera().eye.isApprox(c0.eye));
  EXPECT_NEAR((app.camera().eye - app.camera().target).norm(), (c0.eye - c0.target).norm(), 1e-9);
  const Vec3 t0 = app.camera().target;
  app.mouseDown(MouseButton::Middle, 100, 100);
  app.mouseMove(130, 100);
  app.mouseUp(MouseButton::Middle, 130, 100);
  EXPECT_FALSE(app.camera().target.isApprox(t0));
  const double d0 = (app.camera().eye - app.camera().target).norm();
  app.scroll(2);
  EXPECT_LT((app.camera().eye - app.camera().target).norm(), d0);
  EXPECT_TRUE(app.document().operations.empty()) << "navigation records nothing";
}

TEST_F(StudioTest, OpenAsksAboutUnsavedChangesBeforeTheChooserAndExportIsNamedAfterTheDocument) {
  EXPECT_EQ(app.exportName(), "model.glb");
  app.requestOpenChooser();  // nothing to lose: the chooser at once
  EXPECT_TRUE(app.openRequested);
  EXPECT_FALSE(app.pendingAction());
  app.openRequested = false;
  drawStroke(app, circlePoints(320, 200, 90));
  app.command("create");
  ASSERT_TRUE(app.saveAs(home / "hollow.json"));
  EXPECT_EQ(app.exportName(), "hollow.glb");
  drawStroke(app, circlePoints(200, 200, 40));
  app.command("create");
  app.requestOpenChooser();  // unsaved changes: the question first, the chooser after it
  ASSERT_TRUE(app.pendingAction());
  EXPECT_FALSE(app.openRequested);
  app.resolvePending(StudioApp::Answer::Cancel);
  EXPECT_FALSE(app.openRequested);
  app.requestOpenChooser();
  app.resolvePending(StudioApp::Answer::Discard);
  EXPECT_TRUE(app.openRequested);
  ASSERT_TRUE(app.openAny(home / "hollow.json"));  // the pick: opened without asking again
  EXPECT_FALSE(app.pendingAction());
}

TEST_F(StudioTest, TheHistoryListsTheOperationsAndStepsBackToAnyOfThem) {
  drawStroke(app, circlePoints(320, 200, 110));
  app.command("create");
  const std::uint64_t afterCreate = app.model().digest();
  drawStroke(app, circlePoints(320, 200, 30));
  app.command("create");
  drawStroke(app, circlePoints(200, 120, 25));
  app.command("create");
  const std::uint64_t afterAll = app.model().digest();
  std::size_t applied = 0;
  ASSERT_EQ(app.historyList(applied).size(), 3u);
  EXPECT_EQ(applied, 3u);
  EXPECT_EQ(StudioApp::describe(*app.historyList(applied)[0]), "create body");
  app.stepTo(1);
  EXPECT_EQ(app.model().digest(), afterCreate);
  EXPECT_NE(app.statusLine().find("At step 1: create body"), std::string::npos) << app.statusLine();
  const auto list = app.historyList(applied);
  EXPECT_EQ(list.size(), 3u);  // the undone ones stay listed, to step forward again
  EXPECT_EQ(applied, 1u);
  app.stepTo(3);
  EXPECT_EQ(app.model().digest(), afterAll);
  app.stepTo(0);
  EXPECT_TRUE(app.model().empty());
  app.stepTo(9);  // past the end: nothing
  EXPECT_TRUE(app.model().empty());
  app.redo();
  EXPECT_NE(app.statusLine().find("Redone: create"), std::string::npos) << app.statusLine();
  app.undo();
  EXPECT_NE(app.statusLine().find("Undone: create"), std::string::npos) << app.statusLine();
  // A new operation drops what was undone, as undo does.
  drawStroke(app, circlePoints(320, 200, 80));
  app.command("create");
  EXPECT_EQ(app.historyList(applied).size(), 1u);
  EXPECT_EQ(StudioApp::describe(model::Operation{"loop_extrude", {}, std::nullopt, {{"region", "body"}}}), "loop extrude body");
}

TEST_F(StudioTest, NewResetsTheViewAndPresetsTurnItUpright) {
  drawStroke(app, circlePoints(320, 200, 90));
  app.command("create");
  // Turn and pan away, then a preset: front, framed, +y up, eased there.
  app.mouseDown(MouseButton::Right, 100, 100);
  app.mouseMove(190, 160);
  app.mouseUp(MouseButton::Right, 190, 160);
  EXPECT_NEAR(app.camera().forward().cross(app.camera().up).y(), 0.0, 1e-9) << "the turntable never rolls";
  app.showPreset(ViewPreset::Top);
  app.update(app.now() + 10);  // past the end of the animation
  EXPECT_NEAR(app.camera().forward().dot(Vec3(0, -1, 0)), 1.0, 1e-9);
  const geometry::Box3 box = app.model().bounds();
  EXPECT_LT((app.camera().target - 0.5 * (box.lo + box.hi)).norm(), 1e-9);
  // New starts from the starting view.
  app.mouseDown(MouseButton::Right, 100, 100);
  app.mouseMove(150, 130);
  app.mouseUp(MouseButton::Right, 150, 130);
  app.requestNew();
  app.resolvePending(StudioApp::Answer::Discard);
  ASSERT_TRUE(app.model().empty());
  EXPECT_NEAR(app.camera().forward().dot(Vec3(0, 0, -1)), 1.0, 1e-9);
  EXPECT_NEAR(app.camera().up.y(), 1.0, 1e-9);
  EXPECT_TRUE(app.camera().target.isZero());
}

}  // namespace
}  // namespace cutaway::studio
