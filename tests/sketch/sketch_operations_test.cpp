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

// Looking down -z, 1 pixel = 0.005 world units, the origin at pixel (200, 200).
using fixtures::frontCamera;

// A circle of 120 points unless told (the fixture's default is 96).
Stroke roundStroke(double r, int n = 120, bool reverse = false, double cx = 200, double cy = 200) {
  return fixtures::circleStroke(r, cx, cy, reverse, n);
}

Operation sketchOp(const std::string& type, std::vector<Stroke> strokes, nlohmann::json params = nlohmann::json::object()) {
  if (!params.contains("resolution") && type == "create") params["resolution"] = 72;
  return Operation{type, std::move(strokes), frontCamera(), std::move(params)};
}

using fixtures::body;

void expectGenus(const geometry::Mesh& m, long genus) {
  auto t = geometry::analyzeTopology(m);
  EXPECT_TRUE(t.watertight() && t.manifold() && t.oriented());
  EXPECT_EQ(t.genus(), genus);
}

}  // namespace

TEST(SketchOperations, CircleGivesARotundSymmetricGenus0Solid) {
  History h;
  h.apply(sketchOp("create", {roundStroke(100)}));
  const geometry::Mesh& m = body(h);
  expectGenus(m, 0);
  auto b = m.bounds();
  const double width = b.size().x(), depth = b.size().z();
  EXPECT_NEAR(width, 1.0, 0.05);  // 200 px = 1 world unit
  EXPECT_GE(depth / width, 0.5);
  EXPECT_LE(depth / width, 1.1);
  EXPECT_NEAR(b.hi.z(), -b.lo.z(), 0.02);  // front-back symmetric about the drawing plane
  const double r = 0.5;
  EXPECT_NEAR(geometry::signedVolume(m), 4.0 / 3.0 * M_PI * r * r * r, 0.1 * 4.0 / 3.0 * M_PI * r * r * r);
}

TEST(SketchOperations, AnnulusGivesATorus) {
  History h;
  h.apply(sketchOp("create", {roundStroke(110), roundStroke(45, 90, true)}));
  expectGenus(body(h), 1);
  EXPECT_EQ(geometry::analyzeTopology(body(h)).eulerCharacteristic, 0);
}

TEST(SketchOperations, CutRemovesTheLeftOfTheStrokeAndLeavesAFlatFace) {
  History h;
  h.apply(sketchOp("create", {roundStroke(100)}));
  const double before = geometry::signedVolume(body(h));
  // An upward stroke at x = 230 px: its left (x < 230 px, world x < 0.15) is removed.
  Stroke up({{230, 380}, {230, 200}, {230, 20}});
  h.apply(sketchOp("cut", {up}));
  const geometry::Mesh& m = body(h);
  expectGenus(m, 0);
  EXPECT_LT(geometry::signedVolume(m), before * 0.5);
  const auto& grid = *h.model().region("body").volume;
  const auto& d = grid.dims();
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) {
        const Vec3 x = grid.transform().toWorld(Vec3(i, j, k));
        if (x.x() < 0.15 - 1e-9) ASSERT_GE(grid.get(i, j, k), 0.0f) << "a voxel left of the cut is still inside";
      }
  // The cut face is flat: every vertex on the left edge lies on the plane x = 0.15.
  double minX = 1e9;
  for (const auto& p : m.positions) minX = std::min(minX, p.x());
  EXPECT_NEAR(minX, 0.15, grid.transform().voxelSize);
  std::size_t onFace = 0;
  for (const auto& p : m.positions)
    if (std::abs(p.x() - 0.15) < 0.2 * grid.transform().voxelSize) ++onFace;
  EXPECT_GT(onFace, 50u);
}

TEST(SketchOperations, AStrokeFarOutsideItsViewIsRefusedAndChangesNothing) {
  // The replay fuzzing's case (#11): an extrusion whose second stroke runs from pixel
  // (1e30, 1e30) to (2, 2) used to replay and change the model.
  History h;
  h.apply(sketchOp("create", {roundStroke(100)}));
  const std::uint64_t before = h.model().digest();
  const Operation far = sketchOp("extrude", {roundStroke(30), Stroke({{1e30, 1e30}, {2, 2}})});
  try {
    h.apply(far);
    FAIL() << "the extrusion was applied";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidStroke);
    EXPECT_NE(std::string(e.what()).find("stroke 2, point 0 at pixel (1e+30, 1e+30) lies far outside the 400 x 400 view"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(h.model().digest(), before);
  // Past the window's edge by less than a view (a hand dragging out of the window) is a stroke.
  EXPECT_NO_THROW(requireStrokesInView(sketchOp("cut", {Stroke({{230, 390}, {230, -300}})})));
  EXPECT_THROW(requireStrokesInView(sketchOp("cut", {Stroke({{230, 390}, {230, -401}})})), Error);
  EXPECT_THROW(requireStrokesInView(sketchOp("cut", {Stroke({{230, 390}, {801, 20}})})), Error);
  // A later stage drawn in a larger view of its own (the window grew: second_camera) is within
  // that view.
  Operation grown = sketchOp("extrude", {roundStroke(30), Stroke({{230, 390}, {1900, 20}})});
  grown.params["second_camera"] = frontCamera(1000);
  EXPECT_NO_THROW(requireStrokesInView(grown));
  // A Create through a camera whose eye is its target (replay fuzzing) is refused as a camera
  // problem, not as the grid that could not be placed.
  Operation blind = sketchOp("create", {roundStroke(60)});
  blind.camera->eye = blind.camera->target;
  try {
    h.apply(blind);
    FAIL() << "applied";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("eye and target coincide"), std::string::npos) << e.what();
  }
  EXPECT_EQ(h.model().digest(), before);
}

TEST(SketchOperations, DeactivateKeepsTheVolumeAndReactivateRestoresTheSurface) {
  History h;
  h.apply(sketchOp("create", {roundStroke(100)}));
  Digest before;
  h.model().region("body").volume->digest(before);
  const auto surfaceBefore = geometry::signedVolume(body(h));
  // A cut line upward at x = 200 px ending in a corner turning left: the left half is hidden.
  std::vector<Vec2> pts;
  for (int y = 380; y >= 60; y -= 10) pts.emplace_back(200, y);
  for (int x = 190; x >= 150; x -= 10) pts.emplace_back(x, 60);
  h.apply(sketchOp("deactivate", {Stroke(pts)}));
  Digest after;
  h.model().region("body").volume->digest(after);
  EXPECT_EQ(before.result(), after.result());
  EXPECT_EQ(h.model().region("body").deactivatedParts.size(), 1u);
  EXPECT_EQ(h.model().region("body").deactivatedParts[0].side, 1);
  EXPECT_NEAR(geometry::signedVolume(body(h)), 0.5 * surfaceBefore, 0.05 * surfaceBefore);
  for (const auto& p : body(h).positions) EXPECT_GE(p.x(), -0.01);
  h.apply(Operation{"reactivate", {}, std::nullopt, nlohmann::json::object()});
  EXPECT_NEAR(geometry::signedVolume(body(h)), surfaceBefore, 1e-9);
}

TEST(SketchOperations, UndoAfterEveryOperationIsBitIdentical) {
  History h;
  std::vector<std::uint64_t> digests{h.model().digest()};
  h.apply(sketchOp("create", {roundStroke(100)}));
  digests.push_back(h.model().digest());
  h.apply(sketchOp("create", {roundStroke(40, 60, false, 300, 200)}));
  digests.push_back(h.model().digest());
  h.apply(sketchOp("cut", {Stroke({{120, 20}, {120, 380}})}));
  digests.push_back(h.model().digest());
  for (int i = 3; i > 0; --i) {
    h.undo();
    EXPECT_EQ(h.model().digest(), digests[std::size_t(i - 1)]) << i;
  }
  // Replaying the recorded document gives the same model.
  for (int i = 0; i < 3; ++i) h.redo();
  EXPECT_EQ(replay(h.document()).digest(), digests.back());
}

TEST(SketchOperations, BadStrokesLeaveTheModelUnchanged) {
  History h;
  h.apply(sketchOp("create", {roundStroke(100)}));
  const auto before = h.model().digest();
  auto expectError = [&](const Operation& op) {
    EXPECT_THROW(h.apply(op), Error) << op.type;
    EXPECT_EQ(h.model().digest(), before);
  };
  expectError(sketchOp("create", {}));
  expectError(sketchOp("create", {Stroke({{1, 1}})}));
  expectError(sketchOp("create", {Stroke({{0, 0}, {100, 100}, {100, 0}, {0, 100}}, true)}));
  expectError(sketchOp("create", {Stroke({{0, 0}, {std::nan(""), 3}, {5, 5}}, true)}));
  expectError(sketchOp("cut", {Stroke({{5, 390}, {5, 10}})}));   // left of it there is nothing
  expectError(sketchOp("cut", {Stroke()}));
  expectError(sketchOp("cut", {Stroke({{100, 100}, {300, 300}, {300, 100}, {100, 300}})}));  // crosses itself
  expectError(sketchOp("cut", {Stroke({{std::nan(""), 100}, {300, 300}})}));
  expectError(sketchOp("deactivate", {Stroke({{200, 380}, {200, 20}})}));  // no corner
  Operation noCamera = sketchOp("create", {roundStroke(50)});
  noCamera.camera.reset();
  expectError(noCamera);
}

TEST(SketchOperations, CreateTakesCirclesAsHandsCloseThem) {
  // Drawn 28 and 50 px past the start (and backing up at the end), or stopping 30 px short: the
  // same solid as the circle drawn cleanly, within what the wander of the radius changes.
  History clean;
  clean.apply(sketchOp("create", {Stroke(fixtures::handDrawnCircle(100, -3, 4.0), true)}));
  const double volume = geometry::signedVolume(body(clean));
  for (const auto& [overshoot, hesitate] : std::vector<std::pair<double, double>>{{28, 0}, {50, 0}, {50, 15}, {-30, 0}}) {
    SCOPED_TRACE(testing::Message() << "overshoot " << overshoot << " px, hesitation " << hesitate << " px");
    History h;
    ASSERT_NO_THROW(h.apply(sketchOp("create", {Stroke(fixtures::handDrawnCircle(100, overshoot, 4.0, hesitate), true)})));
    expectGenus(body(h), 0);
    EXPECT_NEAR(geometry::signedVolume(body(h)), volume, 0.02 * volume);
  }
  // A figure eight is refused, naming where it crosses itself.
  History h;
  try {
    h.apply(sketchOp("create", {Stroke(fixtures::figureEight(80), true)}));
    FAIL() << "a figure eight was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("contour 1 crosses itself at pixel ("), std::string::npos) << e.what();
    ASSERT_TRUE(e.pixel().has_value());
    EXPECT_NEAR((*e.pixel())[0], 200, 3);
    EXPECT_NEAR((*e.pixel())[1], 200, 3);
  }
  EXPECT_TRUE(h.model().regions().empty());
}

TEST(SketchOperations, CornerAtTheEndMeansDeactivate) {
  std::vector<Vec2> pts;
  for (int y = 380; y >= 60; y -= 10) pts.emplace_back(200, y);
  auto plain = sketch::classifyCutStroke(Stroke(pts));
  EXPECT_FALSE(plain.deactivate);
  for (int x = 210; x <= 250; x += 10) pts.emplace_back(x, 60);  // turns right at the end
  auto cornered = sketch::classifyCutStroke(Stroke(pts));
  EXPECT_TRUE(cornered.deactivate);
  EXPECT_EQ(cornered.side, -1);
  EXPECT_LT(cornered.line.size(), pts.size());
  EXPECT_EQ(cornered.line.points().back(), Vec2(200, 60));
}

TEST(SketchOperations, CreateWithoutARegionNameMakesTheDefaultRegion) {
  History h;
  h.apply(sketchOp("create", {roundStroke(60)}));
  ASSERT_EQ(h.model().regions().size(), 1u);
  EXPECT_EQ(h.model().regions()[0].name, sketch::kDefaultRegion);
  EXPECT_EQ(std::string(sketch::kDefaultRegion), "body");  // replayed documents name their region so
}
