// The Paint tool as a user drives it: on a split ball with a stone divided inside it, brush and
// pencil strokes (wobbly, hesitant) and a dab become `paint` operations, Fill gives a region
// its background color, Erase removes an example, Multiply runs as a background job (and a
// cancel changes nothing); what Studio records replays to the same model.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cutaway/model/document.h"
#include "cutaway/model/particles.h"
#include "cutaway/section/section_plane.h"
#include "cutaway/section/section_query.h"
#include "fixtures/mesh_fixtures.h"
#include "studio/studio_test_util.h"
#include "studio_app.h"

namespace cutaway::studio {
namespace {

using fixtures::circlePoints;
using fixtures::drawStroke;
using fixtures::linePoints;

// A hesitant, wobbly stroke from a to b: many points, a little sideways jitter, a pause (points
// repeated) and a short step back halfway.
std::vector<Vec2> wobblyStroke(Vec2 a, Vec2 b, int n = 60) {
  const Vec2 d = (b - a).normalized(), side(-d.y(), d.x());
  std::vector<Vec2> out;
  for (int i = 0; i <= n; ++i) {
    const Vec2 p = a + (b - a) * (double(i) / n) + side * (2.5 * std::sin(i * 0.9) + (i % 4 == 0 ? 1.0 : 0.0));
    out.push_back(p);
    if (i == n / 2) {
      out.push_back(p);
      out.push_back(p - 4.0 * d);
      out.push_back(p);
    }
  }
  return out;
}

struct PaintToolTest : fixtures::StudioToolTest {
  std::string outer, stone;  // the ball's rind and the stone divided inside it

  void SetUp() override {
    // A ball, voxelized, split and divided by a circle on the section, as the Section tool does it.
    const geometry::Mesh ball = geometry::makeUvSphere(1.0, 64, 32);
    ASSERT_TRUE(importSaved(ball, "ball"));
    settle();
    selectTool("Section");
    auto controls = app.tool().controls(app);
    findControl<ToolControl::IntSlider>(controls, "Resolution")->set(64);
    ASSERT_TRUE(app.command("voxelize"));
    drawStroke(app, linePoints(Vec2(320, 20), Vec2(320, 380), 40));
    ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
    settle();
    const Vec3 c = app.camera().project(Vec3::Zero());
    drawStroke(app, circlePoints(c.x(), c.y(), 60));
    ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
    ASSERT_EQ(app.model().size(), 2u);
    outer = app.model().regions()[0].name;
    stone = app.model().regions()[1].name;
    const auto size = [&](const std::string& n) { const auto b = app.model().region(n).surface->bounds(); return (b.hi - b.lo).norm(); };
    ASSERT_LT(size(stone), size(outer)) << "the second region is the one inside";
    selectTool("Paint");
  }
  void select(const std::string& label) {
    auto controls = app.tool().controls(app);
    auto* radio = findControl<ToolControl::Radio>(controls, label);
    ASSERT_NE(radio, nullptr) << label;
    radio->select();
  }
  void set(const std::string& label, int v) {
    auto controls = app.tool().controls(app);
    auto* slider = findControl<ToolControl::IntSlider>(controls, label);
    ASSERT_NE(slider, nullptr) << label;
    slider->set(v);
  }
  // The view pixel of the section point (0, y, z) (the split plane is x = 0).
  Vec2 at(double y, double z) const { return app.camera().project(Vec3(0, y, z)).head<2>(); }
  Vec2 center() const { return at(0, 0); }
  // World length of `pixels` on the section at the view's center.
  double worldOf(double pixels) const {
    const geometry::Plane plane = *section::currentSectionPlane(app.model());
    const Vec2 c = center();
    const auto pts = section::strokeOnPlane(app.camera(), geometry::Stroke({c, c + Vec2(pixels, 0)}), plane);
    return (pts[1] - pts[0]).norm();
  }
  void click(const Vec2& p) {
    app.mouseDown(MouseButton::Left, p.x(), p.y());
    app.mouseUp(MouseButton::Left, p.x(), p.y());
  }
  const std::vector<model::ParticleExample>& examples(const std::string& region) const { return app.model().region(region).paint.examples; }
  std::size_t count(const std::string& type) const {
    std::size_t n = 0;
    for (const auto& op : app.document().operations) n += op.type == type;
    return n;
  }
  // Three strokes in the stone and three in the rind, close enough together to be multiplied
  // (their spacing is what the synthesis keeps).
  void paintSome() {
    for (int k = -1; k <= 1; ++k) drawStroke(app, wobblyStroke(at(0.1 * k, -0.15), at(0.1 * k + 0.02, 0.15)));
    for (double y : {0.6, 0.7, 0.8}) drawStroke(app, wobblyStroke(at(y, -0.2), at(y, 0.2)));
    ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
    ASSERT_EQ(examples(stone).size(), 3u);
    ASSERT_EQ(examples(outer).size(), 3u);
  }
};

TEST_F(PaintToolTest, ABrushStrokeIsOnePaintOperationInTheRegionUnderIt) {
  EXPECT_NE(app.tool().hint(app).find("Brush"), std::string::npos) << app.tool().hint(app);
  const std::size_t ops = app.document().operations.size();
  const Vec2 start = at(-0.05, -0.2);
  drawStroke(app, wobblyStroke(start, at(0.03, 0.2)));
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  ASSERT_EQ(app.document().operations.size(), ops + 1);
  const model::Operation& op = app.document().operations.back();
  EXPECT_EQ(op.type, "paint");
  EXPECT_EQ(op.params.value("region", ""), stone) << "recorded: the region under the stroke";
  EXPECT_EQ(op.params.value("tool", ""), "brush");
  EXPECT_DOUBLE_EQ(op.params.value("softness", -1.0), 0.7);
  EXPECT_NEAR(op.params.value("width", 0.0), worldOf(12), 0.03 * worldOf(12)) << "12 pixels at the section, in world units";
  ASSERT_EQ(op.strokes.size(), 1u);
  EXPECT_GT(op.strokes[0].size(), 30u) << "every point the mouse gave";
  EXPECT_TRUE(op.camera.has_value());
  ASSERT_EQ(examples(stone).size(), 1u);
  EXPECT_TRUE(examples(outer).empty());
  EXPECT_NE(app.statusLine().find(stone), std::string::npos) << app.statusLine();
  // The painted example is drawn over the view, where it was painted, as wide as it was drawn.
  Overlay o;
  app.tool().overlay(app, o);
  ASSERT_FALSE(o.lines.empty());
  EXPECT_NEAR(o.lines.front().width, 12.0f, 0.6f) << "the brush's translucent full width";
  EXPECT_LT((o.lines.front().points.front() - start).norm(), 2.0);

  // A wider pencil stroke in the rind: softness 0.
  select("Pencil");
  set("Width", 24);
  drawStroke(app, wobblyStroke(at(-0.7, -0.2), at(-0.68, 0.2)));
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  const model::Operation& pencil = app.document().operations.back();
  EXPECT_EQ(pencil.params.value("tool", ""), "pencil");
  EXPECT_EQ(pencil.params.value("softness", -1.0), 0.0);
  EXPECT_EQ(pencil.params.value("region", ""), outer);
  EXPECT_NEAR(pencil.params.value("width", 0.0), worldOf(24), 0.03 * worldOf(24));
  ASSERT_EQ(examples(outer).size(), 1u);
  EXPECT_EQ(examples(outer)[0].softness, 0.0);

  // A click without a drag is a dab: one point.
  select("Brush");
  click(at(0.1, 0.1));
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  EXPECT_EQ(app.document().operations.back().type, "paint");
  ASSERT_EQ(examples(stone).size(), 2u);
  EXPECT_EQ(examples(stone)[1].points.size(), 1u);
  expectReplays();

  // Undo takes the dab back.
  app.undo();
  EXPECT_EQ(examples(stone).size(), 1u);
  app.redo();
  EXPECT_EQ(examples(stone).size(), 2u);
}

TEST_F(PaintToolTest, FillGivesTheRegionUnderTheClickItsColorAndEraseRemovesAnExample) {
  auto controls = app.tool().controls(app);
  findControl<ToolControl::ColorEdit>(controls, "Color")->set(Color{0.2f, 0.6f, 0.3f, 1});
  ASSERT_TRUE(app.command("fill")) << "key G";
  click(center());
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  EXPECT_EQ(app.document().operations.back().type, "fill");
  EXPECT_EQ(app.document().operations.back().params.value("region", ""), stone);
  EXPECT_FLOAT_EQ(app.model().region(stone).material.color.g, 0.6f);
  EXPECT_NE(app.model().region(outer).material.color.g, 0.6f);

  // Two strokes; Erase near the first removes it, a click far from both only says so.
  select("Brush");
  drawStroke(app, wobblyStroke(at(-0.1, -0.2), at(-0.1, 0.2)));
  drawStroke(app, wobblyStroke(at(0.1, -0.2), at(0.1, 0.2)));
  ASSERT_EQ(examples(stone).size(), 2u);
  const model::ParticleExample second = examples(stone)[1];
  select("Erase");
  const std::size_t ops = app.document().operations.size();
  click(at(0.0, 0.6));
  EXPECT_EQ(app.document().operations.size(), ops);
  EXPECT_NE(app.statusLine().find("No painted particle"), std::string::npos) << app.statusLine();
  click(at(-0.1, 0.0) + Vec2(2, 2));
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  EXPECT_EQ(app.document().operations.back().type, "erase_particle");
  ASSERT_EQ(examples(stone).size(), 1u);
  EXPECT_EQ(examples(stone)[0], second);
  expectReplays();
}

TEST_F(PaintToolTest, MultiplyRunsAsABackgroundJobAndCancelChangesNothing) {
  // Nothing painted yet: a message, nothing changes.
  ASSERT_TRUE(app.command("multiply"));
  EXPECT_NE(app.errorMessage().find("Nothing to multiply"), std::string::npos) << app.errorMessage();
  EXPECT_EQ(app.job(), nullptr);
  app.clearError();
  paintSome();

  // Cancelled at once (at the default resolutions it would run for seconds): the model and the
  // Document as they were, and a note says so.
  const auto digest = app.model().digest();
  const std::size_t ops = app.document().operations.size();
  ASSERT_TRUE(app.command("multiply"));
  ASSERT_NE(app.job(), nullptr);
  app.cancel();  // Esc
  app.waitForJob();
  EXPECT_EQ(app.job(), nullptr);
  EXPECT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  EXPECT_EQ(app.model().digest(), digest);
  EXPECT_EQ(app.document().operations.size(), ops);
  EXPECT_EQ(count("multiply"), 0u);
  EXPECT_NE(app.statusLine().find("cancelled"), std::string::npos) << app.statusLine();
  EXPECT_EQ(app.model().region(stone).derived.get<model::ParticleSet>(), nullptr);
  set("Resolution", 48);
  set("Texture resolution", 48);

  // Run through: the job records one multiply, and each painted region holds its particles.
  ASSERT_TRUE(app.command("multiply"));
  ASSERT_NE(app.job(), nullptr);
  EXPECT_NE(app.statusLine().find("Multiplying"), std::string::npos) << "the status line shows the job";
  EXPECT_EQ(app.model().digest(), digest) << "the shown model stays until the job is done";
  app.waitForJob();
  ASSERT_TRUE(app.errorMessage().empty()) << app.errorMessage();
  EXPECT_EQ(app.document().operations.back().type, "multiply");
  EXPECT_EQ(app.document().operations.back().params.value("resolution", 0), 48);
  for (const std::string& name : {stone, outer}) {
    const auto set = app.model().region(name).derived.get<model::ParticleSet>();
    ASSERT_NE(set, nullptr) << name;
    EXPECT_GT(set->particles.size(), examples(name).size()) << name;
    EXPECT_TRUE(app.model().region(name).paint.multiplied);
  }
  EXPECT_NE(app.statusLine().find("Multiplied"), std::string::npos) << app.statusLine();
  expectReplays();
  // Undo takes the multiply back as one step.
  app.undo();
  EXPECT_EQ(app.model().digest(), digest);
}

TEST_F(PaintToolTest, AStrokeOutsideTheModelOnlyExplains) {
  const auto digest = app.model().digest();
  const std::size_t ops = app.document().operations.size();
  drawStroke(app, wobblyStroke(Vec2(15, 15), Vec2(60, 30)));
  EXPECT_FALSE(app.errorMessage().empty());
  EXPECT_NE(app.errorMessage().find("Nothing was changed"), std::string::npos) << app.errorMessage();
  EXPECT_EQ(app.model().digest(), digest);
  EXPECT_EQ(app.document().operations.size(), ops);
  app.clearError();
  click(Vec2(600, 380));  // a dab outside
  EXPECT_FALSE(app.errorMessage().empty());
  EXPECT_EQ(app.model().digest(), digest);
  app.clearError();
  // Esc while drawing drops the stroke.
  const Vec2 c = center();
  app.mouseDown(MouseButton::Left, c.x(), c.y());
  app.mouseMove(c.x() + 20, c.y());
  app.cancel();
  app.mouseUp(MouseButton::Left, c.x() + 20, c.y());
  EXPECT_EQ(app.document().operations.size(), ops);
}

TEST(PaintToolWithoutSection, SaysToSplitFirst) {
  fixtures::TempDir home;
  StudioApp app{StudioOptions{home.path(), 640, 400, 96, false}};
  app.setTool(3);  // key 4
  ASSERT_EQ(app.tool().name(), "Paint");
  EXPECT_NE(app.tool().hint(app).find("split"), std::string::npos) << app.tool().hint(app);
  drawStroke(app, linePoints(Vec2(300, 200), Vec2(340, 210), 10));
  EXPECT_TRUE(app.document().operations.empty());
  EXPECT_NE(app.statusLine().find("split"), std::string::npos) << app.statusLine();
}

}  // namespace
}  // namespace cutaway::studio
