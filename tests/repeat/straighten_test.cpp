// The straightening stroke (copy-paste paper, Figures 2 and 7): a fence bent along a circular
// arc and straightened by a stroke along the arc has its pickets on a straight line again, a
// pitch apart, and its repetition found; a straight stroke along a straight source moves
// nothing; bad strokes are refused by name.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cutaway/error.h"
#include "cutaway/io/mesh_io.h"
#include "cutaway/model/document.h"
#include "cutaway/model/history.h"
#include "cutaway/model/operation.h"
#include "cutaway/operations.h"
#include "cutaway/repeat/source.h"
#include "cutaway/repeat/straighten.h"
#include "fixtures/mesh_fixtures.h"
#include "fixtures/repeat_fixtures.h"

using namespace cutaway;
using namespace cutaway::repeat;

namespace {

constexpr int kPickets = 8;

fixtures::FenceSpec fenceSpec() {
  fixtures::FenceSpec s;
  s.pickets = kPickets;
  return s;
}

Vec3 bendPoint(const Vec3& p, const fixtures::FenceSpec& s, double radius) { return fixtures::bendFencePoint(p, s, radius); }
geometry::Mesh bend(const geometry::Mesh& m, const fixtures::FenceSpec& s, double radius) { return fixtures::bendFence(m, s, radius); }

// The stroke along the bent fence's middle arc, in pixels of `camera`, from one end to the other.
geometry::Stroke strokeAlongArc(const geometry::Camera& camera, const fixtures::FenceSpec& s, double radius, int points = 40) {
  const double x0 = -0.2, x1 = (s.pickets - 1) * s.pitch + s.picketWidth + 0.2;
  std::vector<Vec2> pts;
  for (int i = 0; i <= points; ++i) pts.push_back(camera.project(bendPoint(Vec3(x0 + (x1 - x0) * i / points, 0.5 * s.height, 0), s, radius)).head<2>());
  return geometry::Stroke(pts);
}

// Each picket's center (the pickets are the first k boxes of makeFence, 8 or more vertices each).
std::vector<Vec3> picketCenters(const geometry::Mesh& m, const geometry::Mesh& straightFence, int pickets) {
  const std::size_t perBox = straightFence.positions.size() / std::size_t(pickets + 2);  // k pickets, 2 rails
  std::vector<Vec3> c;
  for (int j = 0; j < pickets; ++j) {
    Vec3 sum = Vec3::Zero();
    for (std::size_t v = 0; v < perBox; ++v) sum += m.positions[std::size_t(j) * perBox + v];
    c.push_back(sum / double(perBox));
  }
  return c;
}

SourceRepetition analyzeAlongX(const geometry::Mesh& m) {
  const geometry::Box3 b = m.bounds();
  return analyzeSource(m, Axis::X, b.lo.x(), b.hi.x(), 1024);
}

}  // namespace

TEST(Straighten, BentFenceStraightensToALineAPitchApart) {
  const fixtures::FenceSpec spec = fenceSpec();
  const geometry::Mesh fence = fixtures::makeFence(spec);
  const double radius = 5.0;  // the 7.5-long fence turns through 86 degrees
  const geometry::Mesh bent = bend(fence, spec, radius);
  const geometry::Camera camera = itemCamera(bent.bounds());
  const StraightenResult r = straighten(bent, camera, strokeAlongArc(camera, spec, radius));
  EXPECT_EQ(r.axis, Axis::X);
  EXPECT_GT(r.constrainedVertices, 10);
  EXPECT_GT(r.meshVertices, std::size_t(r.constrainedVertices));
  ASSERT_EQ(r.source.positions.size(), bent.positions.size());
  EXPECT_EQ(r.source.triangles, bent.triangles);

  const std::vector<Vec3> centers = picketCenters(r.source, fence, kPickets);
  const double length = (kPickets - 1) * spec.pitch;
  double yLo = 1e300, yHi = -1e300, worstSpacing = 0;
  for (std::size_t j = 0; j < centers.size(); ++j) {
    yLo = std::min(yLo, centers[j].y()), yHi = std::max(yHi, centers[j].y());
    if (j > 0) worstSpacing = std::max(worstSpacing, std::abs((centers[j] - centers[j - 1]).head<2>().norm() - spec.pitch) / spec.pitch);
  }
  EXPECT_LT(yHi - yLo, 0.03 * length) << "the picket centers lie on a horizontal line";
  EXPECT_LT(worstSpacing, 0.05) << "consecutive pickets stay a pitch apart";
  // The pickets stand upright again: each picket's top is above its bottom, not tilted.
  const geometry::Box3 b = r.source.bounds();
  EXPECT_NEAR(b.size().x(), fence.bounds().size().x(), 0.05 * length);
  EXPECT_NEAR(b.size().y(), fence.bounds().size().y(), 0.10 * spec.height);

  const SourceRepetition straight = analyzeAlongX(r.source);
  EXPECT_EQ(straight.split.elements, kPickets);
  EXPECT_NEAR(straight.split.elementLength(), spec.pitch, 0.03);
  // Measured: the bent fence's rasters do not match themselves a wavelength along (no
  // repetition found); straightened, 8 elements of 0.991, centers within 0.030 (0.4% of the
  // length) of a line, spacing within 3.5% of the pitch, height 6% taller (step 1 scales).
  EXPECT_THROW(analyzeAlongX(bent), Error);
}

TEST(Straighten, StraightStrokeOnAStraightFenceMovesLessThanAPixel) {
  const fixtures::FenceSpec spec = fenceSpec();
  const geometry::Mesh fence = fixtures::makeFence(spec);
  const geometry::Camera camera = itemCamera(fence.bounds());
  // Along the middle, a little off the exact horizontal (a hand is never exact): 1 pixel of rise.
  const Vec2 a = camera.project(Vec3(-0.2, 0.5 * spec.height, 0)).head<2>(), b = camera.project(Vec3(7.7, 0.5 * spec.height, 0)).head<2>();
  const StraightenResult r = straighten(fence, camera, geometry::Stroke({a, b + Vec2(0, -1)}));
  EXPECT_EQ(r.axis, Axis::X);
  const double pixel = camera.orthoHeight / camera.height;
  double worst = 0;
  for (std::size_t i = 0; i < fence.positions.size(); ++i) worst = std::max(worst, (r.source.positions[i] - fence.positions[i]).norm());
  EXPECT_LT(worst, pixel) << "worst move " << worst / pixel << " pixels";
}

TEST(Straighten, StraightVerticalStrokeLeavesPointsFixed) {
  const geometry::Mesh column = fixtures::makeColumn(5);
  const geometry::Camera camera = itemCamera(column.bounds());
  const Vec2 a = camera.project(Vec3(0, -0.1, 0)).head<2>(), b = camera.project(Vec3(0, 5.1, 0)).head<2>();
  for (bool step2 : {false, true}) {
    StraightenOptions o;
    o.scaleAdjustment = step2;
    const StraightenResult r = straighten(column, camera, geometry::Stroke({b, Vec2(a.x(), 0.5 * (a.y() + b.y())), a}), o);
    EXPECT_EQ(r.axis, Axis::Y);
    double worst = 0;
    for (std::size_t i = 0; i < column.positions.size(); ++i) worst = std::max(worst, (r.source.positions[i] - column.positions[i]).norm());
    EXPECT_LT(worst, 1e-6) << "step 2: " << step2;
  }
}

TEST(Straighten, PointCloudNormalsTurnWithThePoints) {
  const fixtures::FenceSpec spec = fenceSpec();
  const double radius = 5.0;
  const geometry::Mesh straightCloud = sampleSurface(fixtures::makeFence(spec), 200000);
  ASSERT_EQ(analyzeAlongX(straightCloud).split.elements, kPickets);
  const geometry::Mesh cloud = bend(straightCloud, spec, radius);
  ASSERT_EQ(cloud.normals.size(), cloud.positions.size());
  const geometry::Camera camera = itemCamera(cloud.bounds());
  const StraightenResult r = straighten(cloud, camera, strokeAlongArc(camera, spec, radius));
  ASSERT_EQ(r.source.normals.size(), r.source.positions.size());
  for (const Vec3f& n : r.source.normals) ASSERT_NEAR(n.norm(), 1.0f, 1e-4f);
  EXPECT_EQ(analyzeAlongX(r.source).split.elements, kPickets);
}

TEST(Straighten, RefusesBadStrokesAndSources) {
  const geometry::Mesh fence = fixtures::makeFence(fenceSpec());
  const geometry::Camera camera = itemCamera(fence.bounds());
  auto code = [&](const geometry::Mesh& m, const geometry::Stroke& s) {
    try {
      straighten(m, camera, s);
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("stroke"), std::string::npos) << e.what();
      return e.code();
    }
    return ErrorCode::Internal;
  };
  const Vec2 mid(0.5 * camera.width, 0.5 * camera.height);
  EXPECT_EQ(code(fence, geometry::Stroke()), ErrorCode::InvalidStroke);
  EXPECT_EQ(code(fence, geometry::Stroke({mid})), ErrorCode::InvalidStroke);
  EXPECT_EQ(code(fence, geometry::Stroke({mid, mid, mid})), ErrorCode::InvalidStroke) << "one distinct point";
  EXPECT_EQ(code(fence, geometry::Stroke({mid, mid + Vec2(10, 0)})), ErrorCode::InvalidStroke) << "shorter than a cell";
  EXPECT_EQ(code(fence, geometry::Stroke({mid, Vec2(std::nan(""), 3), mid + Vec2(300, 0)})), ErrorCode::InvalidStroke);
  // A window twice as wide, the fence in its right half: a stroke down the empty left half.
  geometry::Box3 wide = fence.bounds();
  wide.extend(wide.lo - Vec3(wide.size().x(), 0, 0));
  const geometry::Camera wideCamera = itemCamera(wide);
  try {
    straighten(fence, wideCamera, geometry::Stroke({Vec2(100, 20), Vec2(100, wideCamera.height - 20.0)}));
    ADD_FAILURE() << "a stroke that misses the fence";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
    EXPECT_NE(std::string(e.what()).find("misses"), std::string::npos) << e.what();
  }
  geometry::Mesh bad = fence;
  bad.positions[3].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(straighten(bad, camera, geometry::Stroke({mid, mid + Vec2(300, 0)})), Error);
  EXPECT_THROW(straighten(geometry::Mesh(), camera, geometry::Stroke({mid, mid + Vec2(300, 0)})), Error);
  StraightenOptions o;
  o.gridPixels = 0;
  EXPECT_THROW(straighten(fence, camera, geometry::Stroke({mid, mid + Vec2(300, 0)}), o), Error);
}

// The repeat_straighten operation: a bent fence imported into a Document, straightened in
// place by the operation's stroke and camera, analyzed afterwards; replay gives the same
// model, undo the bent one; bad input is refused with the model unchanged.
TEST(RepeatStraightenOperation, StraightensARegionInPlaceReplaysAndUndoes) {
  registerBuiltinOperations();
  const fixtures::FenceSpec spec = fenceSpec();
  const double radius = 5.0;
  const geometry::Mesh bent = bend(fixtures::makeFence(spec), spec, radius);
  fixtures::TempDir dir;
  io::saveMesh(dir.path() / "bent.ply", {io::MeshPart{"fence", &bent}});
  model::Document doc;
  doc.operations.push_back(model::Operation{"import_mesh", {}, std::nullopt, {{"path", (dir.path() / "bent.ply").string()}, {"name", "fence"}}});
  model::History history(doc);
  const auto before = history.model().digest();
  const geometry::Camera camera = itemCamera(history.model().region("fence").surface->bounds());
  model::Operation op{"repeat_straighten", {strokeAlongArc(camera, spec, radius)}, camera, {{"region", "fence"}}};
  history.apply(op);
  const geometry::Mesh& straight = *history.model().region("fence").surface;
  EXPECT_EQ(straight.triangles.size(), bent.triangles.size());
  EXPECT_EQ(analyzeAlongX(straight).split.elements, kPickets);
  EXPECT_EQ(model::replay(history.document()).digest(), history.model().digest());
  nlohmann::json report;
  model::OperationContext ctx;
  ctx.report = &report;
  model::Model again = model::replay(doc);
  model::applyOperation(again, op, ctx);
  EXPECT_EQ(report["axis"], "x");
  EXPECT_GT(report["constrained_vertices"].get<int>(), 10);
  EXPECT_NEAR(report["stroke_length_px"].get<double>(), strokeAlongArc(camera, spec, radius).length(), 1e-9);
  history.undo();
  EXPECT_EQ(history.model().digest(), before);

  model::Model m = history.model();
  const auto digest = m.digest();
  model::Operation noStroke = op, twoStrokes = op, noCamera = op, noRegion = op, badGrid = op, misses = op;
  noStroke.strokes.clear();
  twoStrokes.strokes.push_back(op.strokes.front());
  noCamera.camera.reset();
  noRegion.params["region"] = "gate";
  badGrid.params["grid_pixels"] = 1;
  misses.strokes = {geometry::Stroke({Vec2(2, 2), Vec2(2, camera.height - 2.0)})};
  for (const auto* o : {&noStroke, &twoStrokes, &noCamera, &noRegion, &badGrid, &misses}) {
    EXPECT_THROW(model::applyOperation(m, *o), Error) << o->params.dump() << " " << o->strokes.size();
    EXPECT_EQ(m.digest(), digest);
  }
}
