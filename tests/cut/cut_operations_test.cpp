#include <gtest/gtest.h>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/cut/plane_cut.h"
#include "cutaway/io/image.h"
#include "cutaway/model/history.h"
#include "fixtures/mesh_fixtures.h"
#include "fixtures/operation_fixtures.h"

using namespace cutaway;
using namespace cutaway::model;

namespace {
using fixtures::op;
History layeredFruit(bool hollowFlesh) {
  History h;
  h.apply(op("add_primitive", {{"shape", "sphere"}, {"name", "rind"}, {"radius", 1.0}}));
  h.apply(op("add_primitive", {{"shape", "sphere"}, {"name", "flesh"}, {"radius", 0.8}, {"hollow_when_cut", hollowFlesh}}));
  h.apply(op("add_primitive", {{"shape", "sphere"}, {"name", "seed"}, {"radius", 0.3}}));
  return h;
}
double volumeOf(const Model& m, const std::string& name) { return geometry::signedVolume(*m.region(name).surface); }
}  // namespace

TEST(CutOperations, NestedRegionsBecomeSeparateClosedSolids) {
  History h = layeredFruit(false);
  const double before = volumeOf(h.model(), "rind");
  h.apply(op("plane_cut", {{"planes", {{0, 1, 0, 0}}}}));
  const Model& m = h.model();
  for (const char* name : {"rind", "flesh", "seed"}) {
    auto t = geometry::analyzeTopology(*m.region(name).surface);
    EXPECT_TRUE(t.watertight() && t.oriented()) << name;
    EXPECT_TRUE(m.region(name).visible) << name;
  }
  // Volumes: rind shell = (outer - flesh) halves; flesh = (flesh - seed) half; seed half.
  const double total = volumeOf(m, "rind") + volumeOf(m, "flesh") + volumeOf(m, "seed");
  EXPECT_NEAR(total, 0.5 * before, 1e-9 * before);
  EXPECT_LT(volumeOf(m, "flesh"), 0.5 * 4.0 / 3.0 * M_PI * 0.8 * 0.8 * 0.8);
  EXPECT_EQ(m.region("rind").groupColors.size(), 3u);
  // Undo gives back the uncut model bit for bit.
  const auto cutDigest = m.digest();
  h.undo();
  EXPECT_NEAR(volumeOf(h.model(), "rind"), before, 0);
  h.redo();
  EXPECT_EQ(h.model().digest(), cutDigest);
}

TEST(CutOperations, HollowRegionIsACavityWall) {
  History h = layeredFruit(true);
  h.apply(op("plane_cut", {{"planes", {{0, 1, 0, 0}}}}));
  const Model& m = h.model();
  EXPECT_FALSE(m.region("flesh").visible);
  EXPECT_TRUE(m.region("seed").visible);
  // The half shell: outer wall and cavity wall joined by the ring-shaped cap, a ball topologically.
  auto t = geometry::analyzeTopology(*m.region("rind").surface);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.genus(), 0);
  const double shell = 0.5 * 4.0 / 3.0 * M_PI * (1.0 - 0.512);
  EXPECT_NEAR(volumeOf(m, "rind"), shell, 0.01 * shell);
}

TEST(CutOperations, BadParametersChangeNothing) {
  History h = layeredFruit(false);
  const auto before = h.model().digest();
  EXPECT_THROW(h.apply(op("plane_cut", {{"planes", nlohmann::json::array()}})), Error);
  EXPECT_THROW(h.apply(op("plane_cut", {{"planes", {{0, 0, 0, 1}}}})), Error);
  EXPECT_THROW(h.apply(op("plane_cut", {{"planes", {{0, 1, 0, 5}}}})), Error);  // y + 5 > 0 everywhere: removes everything
  EXPECT_THROW(h.apply(op("plane_cut", {{"planes", {{0, 1, 0, 0}}}, {"outer", "nope"}})), Error);
  EXPECT_THROW(h.apply(op("plane_cut", {{"planes", {{0, 1, 0, 0}}}, {"inner", {"rind"}}})), Error);
  EXPECT_EQ(h.model().digest(), before);
}

TEST(CutOperations, CapImagesTextureTheOuterCaps) {
  fixtures::TempDir dir;
  io::Image green(4, 4);
  for (int i = 0; i < 16; ++i) {
    green.rgba[std::size_t(4 * i + 1)] = 255;
    green.rgba[std::size_t(4 * i + 3)] = 255;
  }
  for (const char* n : {"z.png", "y.png", "x.png"}) io::savePng(dir / n, green);
  History h = layeredFruit(false);
  h.document().baseDir = dir.path();
  h.apply(op("plane_cut", {{"planes", {{0, 1, 0, 0}, {1, 0, 0, 0}}}, {"cap_images", {"x.png", "y.png", "z.png"}}, {"cap_grid", 32}}));
  const Region& rind = h.model().region("rind");
  ASSERT_EQ(rind.groupTextures.size(), 2u);
  EXPECT_EQ(rind.groupTextures[0].group, cut::kGroupCap);
  EXPECT_EQ(rind.groupTextures[0].image->width, 32);
  EXPECT_TRUE(h.model().region("flesh").groupTextures.empty());
  EXPECT_THROW(h.apply(op("plane_cut", {{"planes", {{0, 0, 1, 0}}}, {"cap_images", {"x.png", "missing.png", "z.png"}}})), Error);
}
