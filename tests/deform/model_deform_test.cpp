// Deforming a whole Model on the screen (owada2008 section 7.3, Figure 8): the volumes follow
// the screen mesh, and painted particles are synthesized again rather than displaced.

#include <gtest/gtest.h>

#include <algorithm>

#include "cutaway/deform/barycentric.h"
#include "cutaway/deform/model_deform.h"
#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/model/history.h"
#include "cutaway/paint/region_paint.h"
#include "paint/paint_test_util.h"
#include "section/section_test_util.h"

using namespace cutaway;
using fixtures::sectionOp;

namespace {

geometry::Camera frontCamera() {
  geometry::Camera c;
  c.eye = Vec3(0, 0, 5);
  c.target = Vec3::Zero();
  c.up = Vec3::UnitY();
  c.width = 640;
  c.height = 480;
  return c;
}

// A unit ball voxelized at 64 with dabs 0.08 apart at depth 0.35 on its left (x < 0), multiplied at 64.
model::Model multipliedBall() {
  model::Model m;
  fixtures::addSolid(m, "ball", geometry::makeUvSphere(1.0, 48), 64);
  for (int i = 0; i < 3; ++i) {
    const double a = i * 0.08 / 0.65;
    model::applyOperation(m, sectionOp("paint", {{"points", {{-0.65 * std::cos(a), 0.65 * std::sin(a), 0.0}}}, {"width", 0.04}}));
  }
  model::applyOperation(m, sectionOp("multiply", {{"resolution", 64}, {"texture_resolution", 64}}));
  return m;
}

model::Operation deformOp(const geometry::Camera& c, nlohmann::json anchors, nlohmann::json targets) {
  model::Operation op = sectionOp("deform", {{"anchors", std::move(anchors)}, {"targets", std::move(targets)}});
  op.camera = c;
  return op;
}

// Mean distance from each particle to its k nearest others.
double meanKnn(const std::vector<Vec3>& p, std::size_t k) {
  double sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::vector<double> d;
    for (std::size_t j = 0; j < p.size(); ++j)
      if (j != i) d.push_back((p[i] - p[j]).norm());
    std::partial_sort(d.begin(), d.begin() + std::ptrdiff_t(k), d.end());
    for (std::size_t q = 0; q < k; ++q) sum += d[q];
  }
  return sum / double(p.size() * k);
}

std::vector<Vec3> positions(const model::ParticleSet& s) {
  std::vector<Vec3> out;
  for (const auto& p : s.particles) out.push_back(p.position);
  return out;
}

}  // namespace

TEST(ModelDeform, StretchingAPaintedBallResynthesizesItsParticles) {
  model::Model m = multipliedBall();
  const geometry::Camera cam = frontCamera();
  const auto before = m.region("ball").derived.get<model::ParticleSet>();
  ASSERT_TRUE(before);
  const double volumeBefore = geometry::signedVolume(*m.region("ball").surface);
  // Columns of anchors: two hold the left of the ball (where the examples are, so they are
  // carried rigidly), one beside its right is dragged 60% of the width out: the right half
  // stretches.
  nlohmann::json anchors = nlohmann::json::array(), targets = nlohmann::json::array();
  std::vector<Vec2> anchorPx, targetPx;
  const double width = cam.project(Vec3(1.1, 0, 0)).x() - cam.project(Vec3(-1.1, 0, 0)).x();
  const double drag = 0.6 * width;
  for (double x : {-1.1, -0.3, 1.1})
    for (double y : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
      const Vec3 s = cam.project(Vec3(x, y, 0));
      anchorPx.push_back(s.head<2>());
      targetPx.push_back(s.head<2>() + Vec2(x > 0 ? drag : 0.0, 0.0));
      anchors.push_back({anchorPx.back().x(), anchorPx.back().y()});
      targets.push_back({targetPx.back().x(), targetPx.back().y()});
    }
  nlohmann::json report;
  model::OperationContext ctx;
  ctx.report = &report;
  model::applyOperation(m, deformOp(cam, anchors, targets), ctx);
  const model::Region& ball = m.region("ball");
  EXPECT_EQ(report["regions_resynthesized"], 1);
  // The solid is longer along x, closed, and larger.
  const geometry::Box3 box = ball.surface->bounds();
  EXPECT_GT(box.hi.x() - box.lo.x(), 2.6);  // 2 before
  EXPECT_NEAR(box.hi.y() - box.lo.y(), 2.0, 0.5);  // ARAP bulges a little across a stretch
  EXPECT_TRUE(geometry::analyzeTopology(*ball.surface).watertight());
  const double volumeAfter = geometry::signedVolume(*ball.surface);
  EXPECT_GT(volumeAfter, 1.2 * volumeBefore);
  // The examples moved with it; the particles were synthesized again: their spacing is the
  // examples' as before, and their number grew with the layer.
  const auto after = ball.derived.get<model::ParticleSet>();
  ASSERT_TRUE(after);
  EXPECT_NE(after, before);
  const double knnBefore = meanKnn(positions(*before), 4), knnAfter = meanKnn(positions(*after), 4);
  EXPECT_NEAR(knnAfter / knnBefore, 1.0, 0.10);
  EXPECT_GT(after->particles.size(), before->particles.size());
  // Plain displacement of the old particles would spread them out: the contrast.
  std::vector<Vec3> displaced;
  {
    // The same deformation applied to the old particle positions (a second model, deformed
    // with the particles carried as examples would be, through the public point mapping).
    model::Model probe = multipliedBall();
    model::Region& pr = probe.region("ball");
    pr.paint.multiplied = false;  // carry only
    pr.paint.examples.clear();
    for (const auto& p : before->particles) {
      model::ParticleExample e;
      e.points = {p.position};
      pr.paint.examples.push_back(e);
    }
    deform::deformModel(probe, cam, anchorPx, targetPx);
    for (const auto& e : probe.region("ball").paint.examples) displaced.push_back(e.points[0]);
  }
  EXPECT_GT(meanKnn(displaced, 4) / knnBefore, 1.10) << "re-synthesized: " << knnAfter / knnBefore;
}

TEST(ModelDeform, ReplaysUndoesAndRefusesBadInput) {
  model::Document doc;
  doc.operations.push_back(sectionOp("add_primitive", {{"shape", "sphere"}, {"radius", 1.0}, {"name", "ball"}}));
  doc.operations.push_back(sectionOp("voxelize_region", {{"region", "ball"}, {"resolution", 40}}));
  model::History h(doc);
  const auto digest = h.model().digest();
  const geometry::Camera cam = frontCamera();
  h.apply(deformOp(cam, {{200, 240}, {440, 240}}, {{200, 240}, {440, 300}}));
  EXPECT_NE(h.model().digest(), digest);
  EXPECT_EQ(model::replay(h.document()).digest(), h.model().digest());
  h.undo();
  EXPECT_EQ(h.model().digest(), digest);
  for (const auto& bad : {deformOp(cam, {{200, 240}}, {{210, 240}}),                          // one anchor
                          deformOp(cam, {{200, 240}, {440, 240}}, {{200, 240}}),              // counts differ
                          deformOp(cam, {{200, 240}, {201, 240}}, {{200, 240}, {300, 240}}),  // one vertex
                          deformOp(cam, {{200, 240}, {440, 240}}, {{200, 240}, {NAN, 240}})}) {
    EXPECT_THROW(h.apply(bad), Error);
    EXPECT_EQ(h.model().digest(), digest);
  }
  model::Operation noCamera = sectionOp("deform", {{"anchors", {{1, 1}, {2, 2}}}, {"targets", {{1, 1}, {2, 2}}}});
  EXPECT_THROW(h.apply(noCamera), Error);
}

// A split hides half of each region's surface, not of its volume: the deformed volume keeps
// the hidden half (a regression: the new grid was once laid over the shown surface only).
TEST(ModelDeform, ASplitModelKeepsItsHiddenHalf) {
  model::Model m;
  fixtures::addSolid(m, "ball", geometry::makeUvSphere(1.0, 32), 40);
  const geometry::Camera cam = frontCamera();
  const Vec3 c = cam.project(Vec3::Zero());
  model::applyOperation(m, model::Operation{"split", {geometry::Stroke({Vec2(c.x(), 20), Vec2(c.x(), cam.height - 20.0)})}, cam, {}});
  ASSERT_LT(m.region("ball").surface->bounds().hi.x(), 0.1);  // half of it shown
  // Pins only: nothing moves, and the whole ball must still be there.
  const nlohmann::json pins = {{100, 100}, {540, 100}, {320, 420}};
  model::applyOperation(m, deformOp(cam, pins, pins));
  const volume::ScalarGrid& g = *m.region("ball").volume;
  double lo = 1e300, hi = -1e300;
  for (int k = 0; k < g.dims().z(); ++k)
    for (int j = 0; j < g.dims().y(); ++j)
      for (int i = 0; i < g.dims().x(); ++i)
        if (g.get(i, j, k) < 0) {
          const double x = g.transform().toWorld(Vec3(i, j, k)).x();
          lo = std::min(lo, x);
          hi = std::max(hi, x);
        }
  EXPECT_LT(lo, -0.9);
  EXPECT_GT(hi, 0.9);
}

// The live preview (Studio's Deform tool while dragging) moves the surfaces where the
// deformation on release puts them: the same screen mesh and handles, surface vertices carried
// instead of volumes resampled. Pins that stay move nothing; the model given is not touched.
TEST(DeformPreview, ShowsWhereTheDeformationPutsTheSurfaces) {
  model::Model m;
  fixtures::addSolid(m, "ball", geometry::makeUvSphere(1.0, 48), 64);
  const auto digest = m.digest();
  const geometry::Camera cam = frontCamera();
  const std::vector<Vec2> anchors{{200, 240}, {440, 240}, {320, 120}};
  deform::DeformPreview preview(m, cam);
  preview.setAnchors(anchors);

  model::Model shown;
  preview.deform(anchors, shown);  // nothing dragged yet
  const auto& rest = m.region("ball").surface->positions;
  const auto& still = shown.region("ball").surface->positions;
  ASSERT_EQ(still.size(), rest.size());
  double worst = 0;
  for (std::size_t i = 0; i < rest.size(); ++i) worst = std::max(worst, (still[i] - rest[i]).norm());
  EXPECT_LT(worst, 1e-9);

  std::vector<Vec2> targets = anchors;
  targets[1] += Vec2(80, 20);  // the right side pulled out and down
  preview.deform(targets, shown);
  EXPECT_EQ(m.digest(), digest) << "the preview changed the model it was given";
  EXPECT_EQ(shown.region("ball").surface->triangleCount(), m.region("ball").surface->triangleCount());
  EXPECT_EQ(preview.deformedScreen().size(), preview.screenMesh().vertices.size());

  model::Model released = m;
  std::vector<Vec2> a(anchors.begin(), anchors.end()), t(targets.begin(), targets.end());
  deform::deformModel(released, cam, a, t);
  const geometry::Box3 p = shown.region("ball").surface->bounds(), r = released.region("ball").surface->bounds();
  const double voxel = 2.0 / 64;
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(p.lo[axis], r.lo[axis], 2.5 * voxel) << "axis " << axis;
    EXPECT_NEAR(p.hi[axis], r.hi[axis], 2.5 * voxel) << "axis " << axis;
  }
  EXPECT_GT(p.hi.x(), m.region("ball").surface->bounds().hi.x() + 0.2) << "the pulled side did not follow";
}

TEST(DeformPreview, RefusesWhatTheDeformationRefuses) {
  model::Model m;
  fixtures::addSolid(m, "ball", geometry::makeUvSphere(1.0, 24), 24);
  const geometry::Camera cam = frontCamera();
  deform::DeformPreview preview(m, cam);
  model::Model out;
  EXPECT_THROW(preview.deform({{1, 1}, {2, 2}}, out), Error);        // no anchors yet
  EXPECT_THROW(preview.setAnchors({{200, 240}}), Error);              // one anchor
  EXPECT_THROW(preview.setAnchors({{200, 240}, {201, 240}}), Error);  // one mesh vertex
  preview.setAnchors({{200, 240}, {440, 240}});
  EXPECT_THROW(preview.deform({{200, 240}}, out), Error);            // one target for two anchors
  EXPECT_THROW(preview.deform({{200, 240}, {NAN, 240}}, out), Error);
  EXPECT_THROW(deform::DeformPreview(model::Model{}, cam), Error);    // nothing to deform
  deform::ModelDeformOptions tiny;
  tiny.cellPixels = 1;
  EXPECT_THROW(deform::DeformPreview(m, cam, tiny), Error);
}

// Two painted regions are synthesized again side by side (two at a time): each gets what a
// synthesis of it alone on the deformed model gives, and Cancel during it throws.
TEST(ModelDeform, ResynthesizesSeveralRegionsAsEachAlone) {
  model::Model m;
  for (const auto& [name, x] : {std::pair<std::string, double>{"left", -1.2}, {"right", 1.2}}) {
    geometry::Mesh ball = geometry::makeUvSphere(1.0, 32);
    for (Vec3& p : ball.positions) p.x() += x;
    fixtures::addSolid(m, name, ball, 48);
    for (int i = 0; i < 3; ++i)
      model::applyOperation(m, sectionOp("paint", {{"region", name}, {"points", {{x - 0.5, 0.1 * i, 0.0}}}, {"width", 0.05}}));
    model::applyOperation(m, sectionOp("multiply", {{"region", name}, {"resolution", 48}, {"texture_resolution", 32}}));
  }
  geometry::Camera cam = frontCamera();
  cam.eye = Vec3(0, 0, 8);
  std::vector<Vec2> anchors, targets;
  for (double x : {-2.3, 0.0, 2.3}) {
    anchors.push_back(cam.project(Vec3(x, 0, 0)).head<2>());
    targets.push_back(anchors.back() + Vec2(x > 1 ? 40.0 : 0.0, 0.0));
  }
  anchors.push_back(cam.project(Vec3(0, 1.2, 0)).head<2>());
  targets.push_back(anchors.back());
  {
    model::Model cancelled = m;
    int calls = 0;
    deform::ModelDeformOptions o;
    o.progress = [&](double f, std::string_view) { return f < 0.7 || ++calls < 3; };
    try {
      deform::deformModel(cancelled, cam, anchors, targets, o);
      ADD_FAILURE() << "Cancel was not honoured";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::Cancelled) << e.what();
    }
  }
  // (On one core the regions go one after the other; the result must be the same.)
  deform::ModelDeformReport rep;
  deform::deformModel(m, cam, anchors, targets, {}, &rep);
  EXPECT_EQ(rep.regionsResynthesized, 2u);
  for (const char* name : {"left", "right"}) {
    const model::Region& r = m.region(name);
    paint::MultiplyOptions mo;
    mo.resolution = r.paint.resolution;
    mo.textureResolution = r.paint.textureResolution;
    mo.synthesis.seed = r.paint.seed;
    const paint::MultiplyResult alone = paint::multiplyRegion(m, name, mo);
    const auto together = r.derived.get<model::ParticleSet>();
    ASSERT_TRUE(together);
    ASSERT_EQ(together->particles.size(), alone.particles->particles.size()) << name;
    ASSERT_GT(together->particles.size(), 3u);
    for (std::size_t i = 0; i < together->particles.size(); ++i)
      ASSERT_EQ(together->particles[i].position, alone.particles->particles[i].position) << name << " particle " << i;
  }
}
