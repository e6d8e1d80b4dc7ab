// The repeat_paste operation and the strokes that feed it: a stroke over a fence's pickets in
// a view finds its elements, the handles drawn as strokes land on the ground and stand up from
// the path's end, the pasted region replays, undoes and refuses bad input with the model
// unchanged.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/io/mesh_io.h"
#include "cutaway/model/document.h"
#include "cutaway/model/history.h"
#include "cutaway/operations.h"
#include "cutaway/repeat/handle_strokes.h"
#include "fixtures/mesh_fixtures.h"
#include "fixtures/repeat_fixtures.h"

using namespace cutaway;
using namespace cutaway::repeat;

namespace {

// A fence of 7 pickets (pitch 1) as a region, seen from the front and a little above.
struct FenceScene {
  model::Model model;
  geometry::Camera camera;
  FenceScene() {
    registerBuiltinOperations();
    fixtures::FenceSpec spec;
    spec.pickets = 7;
    model::Region r;
    r.name = "fence";
    r.surface = std::make_shared<const geometry::Mesh>(fixtures::makeFence(spec));
    model.add(std::move(r));
    camera.eye = Vec3(3.25, 4, 14);
    camera.target = Vec3(3.25, 1.5, 0);
    camera.width = 800;
    camera.height = 600;
  }
  Vec2 pixel(const Vec3& x) const { return camera.project(x).head<2>(); }
  // The stroke over the pickets, a little wobbly.
  geometry::Stroke overPickets() const {
    std::vector<Vec2> pts;
    for (int i = 0; i <= 30; ++i) pts.push_back(pixel(Vec3(6.5 * i / 30.0, 1.5 + 0.05 * std::sin(i), 0)));
    return geometry::Stroke(pts);
  }
};

Handles straightHandles(double length, double height) {
  Handles h;
  h.path = {Vec3(0, 0, 4), Vec3(length, 0, 4)};
  h.verticalFrom = h.path.front();
  h.verticalTo = h.path.front() + Vec3(0, height, 0);
  return h;
}

model::Operation pasteOp(const FenceScene& s, const Handles& h, bool withStroke = true) {
  model::Operation op;
  op.type = "repeat_paste";
  op.params = {{"region", "fence"}, {"handles", handlesToJson(h)}, {"name", "long-fence"}};
  if (withStroke) {
    op.strokes.push_back(s.overPickets());
    op.camera = s.camera;
  }
  return op;
}

}  // namespace

TEST(RepeatStrokes, TheStrokeOverThePicketsSpansThemAlongTheAxis) {
  const FenceScene s;
  const auto [lo, hi] = strokeAxisSpan(Alignment{}, Axis::X, s.camera, s.overPickets());
  EXPECT_NEAR(lo, 0.0, 0.05);
  EXPECT_NEAR(hi, 6.5, 0.05);
  EXPECT_THROW(strokeAxisSpan(Alignment{}, Axis::X, s.camera, geometry::Stroke({Vec2(1, 1)})), Error);
}

TEST(RepeatStrokes, HandleStrokesLandOnTheGroundAndStandUpFromThePathsEnd) {
  geometry::Camera cam;
  cam.eye = Vec3(0, 6, 10);
  cam.target = Vec3(0, 0, 0);
  cam.width = 800;
  cam.height = 600;
  std::vector<Vec2> path, up;
  for (int i = 0; i <= 20; ++i) path.push_back(cam.project(Vec3(-3 + 0.3 * i, 0, std::sin(0.3 * i))).head<2>());
  const Vec3 end(3, 0, std::sin(6.0));
  for (int i = 0; i <= 10; ++i) up.push_back(cam.project(end + Vec3(0, 0.2 * i, 0)).head<2>() + Vec2(0.3 * std::sin(i), 0));
  const Handles h = handlesFromStrokes(cam, geometry::Stroke(path), geometry::Stroke(up), 0.0);
  ASSERT_EQ(h.path.size(), path.size());
  for (const Vec3& p : h.path) EXPECT_NEAR(p.y(), 0.0, 1e-9);
  EXPECT_NEAR((h.path.front() - Vec3(-3, 0, 0)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((h.verticalFrom - h.path.back()).norm(), 0.0, 1e-12) << "the vertical stroke starts at the path's far end";
  EXPECT_NEAR(h.verticalLength(), 2.0, 0.05);
  // Drawn downward from the end: no rise.
  EXPECT_THROW(handlesFromStrokes(cam, geometry::Stroke(path), geometry::Stroke({up.front(), up.front() + Vec2(0, 150)}), 0.0), Error);
  std::vector<Vec2> sky{Vec2(10, 2), Vec2(700, 3)};  // above the horizon: misses the ground
  EXPECT_THROW(handlesFromStrokes(cam, geometry::Stroke(sky), geometry::Stroke(up), 0.0), Error);
}

TEST(RepeatPasteOperation, AddsTheFenceAlongThePathAndReplaysAndUndoes) {
  FenceScene s;
  model::Model m = s.model;
  nlohmann::json report;
  model::OperationContext ctx;
  ctx.report = &report;
  model::applyOperation(m, pasteOp(s, straightHandles(10.2, 3.0)), ctx);
  ASSERT_TRUE(m.find("long-fence"));
  EXPECT_EQ(report["elements"].get<int>(), 7);
  EXPECT_NEAR(report["element_length"].get<double>(), 1.0, 0.005);
  EXPECT_EQ(report["repetitions"].get<int>(), 10);
  const geometry::Box3 b = m.region("long-fence").surface->bounds();
  EXPECT_NEAR(b.lo.z(), 4 - 0.2, 0.05) << "the fence stands on the path, its depth centered";
  EXPECT_NEAR(b.size().y(), 3.0, 0.05);
  EXPECT_TRUE(m.find("fence")) << "the source stays";

  // Without the stroke the whole fence stretches as one piece.
  model::Model whole = s.model;
  model::applyOperation(whole, pasteOp(s, straightHandles(10.2, 3.0), false), ctx);
  EXPECT_EQ(report["repetitions"].get<int>(), 1);

  // In a Document: the fence imported from a file, pasted, replayed, undone.
  fixtures::TempDir dir;
  io::saveMesh(dir.path() / "fence.ply", {io::MeshPart{"fence", s.model.region("fence").surface.get()}});
  model::Document doc;
  doc.operations.push_back(model::Operation{"import_mesh", {}, std::nullopt, {{"path", (dir.path() / "fence.ply").string()}, {"name", "fence"}}});
  model::History history(doc);
  const auto before = history.model().digest();
  history.apply(pasteOp(s, straightHandles(10.2, 3.0)));
  EXPECT_TRUE(history.model().find("long-fence"));
  EXPECT_EQ(model::replay(history.document()).digest(), history.model().digest());
  history.undo();
  EXPECT_EQ(history.model().digest(), before);
}

TEST(RepeatPasteOperation, RefusesBadInputAndLeavesTheModelAsItWas) {
  FenceScene s;
  const auto digest = s.model.digest();
  model::Operation noHandles = pasteOp(s, straightHandles(10, 3));
  noHandles.params.erase("handles");
  model::Operation noCamera = pasteOp(s, straightHandles(10, 3));
  noCamera.camera.reset();
  model::Operation shortPath = pasteOp(s, straightHandles(0.2, 3));
  model::Operation badAxis = pasteOp(s, straightHandles(10, 3));
  badAxis.params["axis"] = "z";
  model::Operation noRegion = pasteOp(s, straightHandles(10, 3));
  noRegion.params["region"] = "gate";
  model::Operation brokenHandles = pasteOp(s, straightHandles(10, 3));
  brokenHandles.params["handles"]["path"] = nlohmann::json::array({{0, 0, 0}});
  for (const auto* op : {&noHandles, &noCamera, &shortPath, &badAxis, &noRegion, &brokenHandles}) {
    EXPECT_THROW(model::applyOperation(s.model, *op), Error) << op->params.dump();
    EXPECT_EQ(s.model.digest(), digest);
  }
}

// The ROI lassoed in the main view (`roi_polygon`, pixels of `roi_camera` or of the operation's
// camera): only the lassoed pickets are aligned, analyzed and pasted; the Document keeps the
// lasso, so replay gives the same region; bad polygons and cameras are refused.
TEST(RepeatPasteOperation, PastesOnlyTheLassoedPart) {
  FenceScene s;
  // A loop around the first four pickets (x in [0, 3.5]); the rails reach beyond it.
  nlohmann::json polygon = nlohmann::json::array();
  for (int i = 0; i < 40; ++i) {
    const double t = 2 * 3.14159265358979 * i / 40;
    const Vec2 q = s.pixel(Vec3(1.75 + 2.5 * std::cos(t), 1.5 + 2.6 * std::sin(t), 0));
    polygon.push_back({q.x(), q.y()});
  }
  model::Operation op = pasteOp(s, straightHandles(8.1, 3.0), false);
  op.params["roi_polygon"] = polygon;
  op.camera = s.camera;  // no stroke: the lasso's camera is the operation's
  model::Model m = s.model;
  nlohmann::json report;
  model::OperationContext ctx;
  ctx.report = &report;
  model::applyOperation(m, op, ctx);
  EXPECT_EQ(report["repetitions"].get<int>(), 1);
  EXPECT_NEAR(report["scale"].get<double>(), 1.0, 0.02) << "the pickets' height: nothing taller was lassoed";
  const geometry::Box3 b = m.region("long-fence").surface->bounds();
  EXPECT_NEAR(b.size().x(), 8.1, 0.1) << "the four pickets stretched along the path";

  // With the stroke over the four pickets, drawn in another view: roi_camera keeps the lasso's.
  geometry::Camera side = s.camera;
  side.eye = Vec3(1.75, 2, 12);
  side.target = Vec3(1.75, 1.5, 0);
  std::vector<Vec2> over;
  for (int i = 0; i <= 30; ++i) over.push_back(side.project(Vec3(-0.2 + 3.9 * i / 30.0, 1.5 + 0.05 * std::sin(i), 0)).head<2>());
  model::Operation analyzed = pasteOp(s, straightHandles(8.1, 3.0), false);
  analyzed.params["roi_polygon"] = polygon;
  analyzed.params["roi_camera"] = s.camera;
  analyzed.strokes.push_back(geometry::Stroke(over));
  analyzed.camera = side;
  model::Model m2 = s.model;
  model::applyOperation(m2, analyzed, ctx);
  EXPECT_EQ(report["elements"].get<int>(), 4) << report.dump();
  EXPECT_NEAR(report["element_length"].get<double>(), 1.0, 0.02) << report.dump();
  EXPECT_EQ(report["repetitions"].get<int>(), 8);

  // In a Document: saved, loaded, replayed to the same region.
  fixtures::TempDir dir;
  io::saveMesh(dir.path() / "fence.ply", {io::MeshPart{"fence", s.model.region("fence").surface.get()}});
  model::Document doc;
  doc.operations.push_back(model::Operation{"import_mesh", {}, std::nullopt, {{"path", (dir.path() / "fence.ply").string()}, {"name", "fence"}}});
  model::History history(doc);
  history.apply(analyzed);
  const model::Document back = model::Document::fromJson(history.document().toJson());
  EXPECT_EQ(model::replay(back).digest(), history.model().digest());

  // Refused, the model unchanged.
  const auto digest = s.model.digest();
  auto with = [&](const nlohmann::json& roi, bool camera = true) {
    model::Operation bad = pasteOp(s, straightHandles(8.1, 3.0), false);
    bad.params["roi_polygon"] = roi;
    if (camera) bad.camera = s.camera;
    return bad;
  };
  model::Operation cameraAlone = pasteOp(s, straightHandles(8.1, 3.0), false);
  cameraAlone.params["roi_camera"] = s.camera;
  model::Operation badCamera = with(polygon);
  badCamera.params["roi_camera"] = {{"width", -3}};
  const std::vector<model::Operation> bad{
      with(nlohmann::json::array({{1, 1}, {20, 1}})),                        // too few points
      with(nlohmann::json::array({{1, 1}, {20, 1}, {20, 20}, {1, 20}})),     // around nothing
      with(nlohmann::json::array({{1, 1}, {"x", 1}, {20, 20}})),             // not a number
      with(polygon, false),                                                  // no camera
      cameraAlone, badCamera};
  for (const model::Operation& o : bad) {
    try {
      model::applyOperation(s.model, o);
      ADD_FAILURE() << "accepted " << o.params.dump().substr(0, 200);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
      EXPECT_NE(std::string(e.what()).find("roi_"), std::string::npos) << e.what();
    }
    EXPECT_EQ(s.model.digest(), digest);
  }
}

// A pasted fence merged into the Model as a solid (the issue: "voxelized and unioned, so it can
// then be cut, divided and painted"): its copies, rails overlapping the boards, become one
// closed surface, which a plane cut opens with caps.
TEST(RepeatPasteOperation, APastedCopyVoxelizesIntoOneSolidThatCuts) {
  FenceScene s;
  model::Model m = s.model;
  model::applyOperation(m, pasteOp(s, straightHandles(10.2, 3.0)));
  const geometry::MeshTopology pasted = geometry::analyzeTopology(*m.region("long-fence").surface);
  EXPECT_GT(pasted.components, 10u) << "boards and rails are separate boxes before";
  nlohmann::json report;
  model::OperationContext ctx;
  ctx.report = &report;
  model::applyOperation(m, model::Operation{"voxelize_region", {}, std::nullopt, {{"region", "long-fence"}, {"resolution", 160}}}, ctx);
  const model::Region& solid = m.region("long-fence");
  ASSERT_TRUE(solid.volume.has_value());
  const geometry::MeshTopology merged = geometry::analyzeTopology(*solid.surface);
  EXPECT_TRUE(merged.watertight());
  EXPECT_EQ(merged.components, 1u) << "the rails join the boards: one solid";
  EXPECT_GT(geometry::signedVolume(*solid.surface), 0.0);
  // A cut across the boards, through the middle of the copy.
  const double mid = 0.5 * (solid.surface->bounds().lo.x() + solid.surface->bounds().hi.x());
  model::applyOperation(m, model::Operation{"plane_cut", {}, std::nullopt, {{"planes", {{1.0, 0.0, 0.0, -mid}}}, {"outer", "long-fence"}, {"inner", nlohmann::json::array()}}});
  const geometry::Mesh& cut = *m.region("long-fence").surface;
  EXPECT_TRUE(geometry::analyzeTopology(cut).watertight()) << "the cut solid is capped";
  EXPECT_LE(cut.bounds().hi.x(), mid + 1e-6);
}
