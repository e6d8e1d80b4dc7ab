// The model layer on its own: this program links cutaway::model and the modules below it, no
// sketch or cut object, and registers only the region operations. That it links and replays
// is the proof that model depends on no module above it.

#include <gtest/gtest.h>

#include <cmath>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/model/document.h"
#include "cutaway/model/operation.h"

namespace cutaway::model {
namespace {

Document regionDocument() {
  Document d;
  d.operations = {
      Operation{"add_primitive", {}, std::nullopt, {{"shape", "sphere"}, {"radius", 1.0}, {"segments", 96}, {"name", "ball"}}},
      Operation{"add_primitive", {}, std::nullopt, {{"shape", "box"}, {"size", {1, 2, 3}}, {"name", "brick"}}},
      Operation{"transform_region", {}, std::nullopt, {{"region", "brick"}, {"translate", {5, 0, 0}}, {"scale", 2}}},
      Operation{"set_material", {}, std::nullopt, {{"region", "ball"}, {"color", "#336699"}}},
      Operation{"set_flags", {}, std::nullopt, {{"region", "ball"}, {"hollow_when_cut", true}}},
  };
  return d;
}

TEST(ModelLayer, RegistersOnlyItsOwnOperations) {
  const auto types = operationTypes();
  const std::vector<std::string> expected{"add_primitive",  "import_mesh",   "remove_region",   "rename_region",
                                          "set_flags",      "set_material",  "transform_region"};
  EXPECT_EQ(types, expected);
  Model m;
  try {
    applyOperation(m, Operation{"create", {}, std::nullopt, {}});
    FAIL() << "a sketch operation replayed without the sketch module";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown operation 'create'"), std::string::npos) << e.what();
  }
}

TEST(ModelLayer, ReplaysADocumentOfRegionOperations) {
  const Document d = Document::fromJson(regionDocument().toJson());
  const Model m = replay(d);
  ASSERT_EQ(m.size(), 2u);
  const Region& ball = m.region("ball");
  EXPECT_NEAR(geometry::signedVolume(*ball.surface), 4.0 / 3.0 * M_PI, 0.01 * 4.0 / 3.0 * M_PI);
  EXPECT_TRUE(ball.hollowWhenCut);
  EXPECT_NEAR(ball.material.color.b, 0x99 / 255.0, 1e-6);
  const Region& brick = m.region("brick");
  EXPECT_NEAR(geometry::signedVolume(*brick.surface), 6.0 * 8.0, 1e-9);  // 1 x 2 x 3, scaled by 2
  const auto box = brick.surface->bounds();
  EXPECT_NEAR(box.center().x(), 5.0, 1e-12);
  EXPECT_NEAR(box.size().z(), 6.0, 1e-12);
  EXPECT_EQ(replay(d).digest(), m.digest());
}

}  // namespace
}  // namespace cutaway::model
