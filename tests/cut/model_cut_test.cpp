// The prepared whole-Model cut: one ModelCutter gives, plane after plane, exactly what the
// plane_cut operation gives, and a failed cut leaves the model unchanged.

#include "cutaway/cut/model_cut.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "cutaway/cut/plane_cut.h"
#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/model/history.h"
#include "fixtures/operation_fixtures.h"

using namespace cutaway;
using namespace cutaway::model;

namespace {

using fixtures::op;

Model fruit() {
  Model m;
  applyOperation(m, op("add_primitive", {{"shape", "sphere"}, {"name", "rind"}, {"radius", 1.0}}));
  applyOperation(m, op("add_primitive", {{"shape", "sphere"}, {"name", "flesh"}, {"radius", 0.8}}));
  applyOperation(m, op("add_primitive", {{"shape", "sphere"}, {"name", "seed"}, {"radius", 0.3}, {"hollow_when_cut", true}}));
  return m;
}

TEST(ModelCutter, EachCutOfOnePreparedCutterEqualsThePlaneCutOperation) {
  const Model source = fruit();
  const cut::ModelCutter cutter(source);
  for (double d : {-0.5, -0.1, 0.0, 0.25, 0.6}) {
    const std::vector<cut::Plane> planes{{Vec3(0.3, 1.0, -0.2), d}};
    Model viaCutter = source;
    cutter.cut(planes, viaCutter);
    Model viaOp = source;
    applyOperation(viaOp, op("plane_cut", {{"planes", {{0.3, 1.0, -0.2, d}}}}));
    EXPECT_EQ(viaCutter.digest(), viaOp.digest()) << "d = " << d;
    EXPECT_TRUE(geometry::analyzeTopology(*viaCutter.region("rind").surface).watertight());
    EXPECT_FALSE(viaCutter.region("seed").visible) << "a hollow region is only its parent's cavity wall";
  }
}

TEST(ModelCutter, OverridesFillAndColors) {
  const Model source = fruit();
  cut::ModelCutOptions options;
  options.fillInner = true;
  options.capColor = Color{0, 1, 0, 1};
  const cut::ModelCutter cutter(source, options);
  Model m = source;
  cutter.cut({cut::Plane{Vec3(0, 0, 1), 0}}, m);
  EXPECT_TRUE(m.region("seed").visible);
  EXPECT_NEAR(geometry::signedVolume(*m.region("seed").surface), 0.5 * 4.0 / 3.0 * M_PI * 0.027, 0.005);
  ASSERT_GE(m.region("rind").groupColors.size(), 3u);
  EXPECT_EQ(m.region("rind").groupColors[cut::kGroupCap], (Color{0, 1, 0, 1}));
}

TEST(ModelCutter, APlaneSetRemovingEverythingThrowsAndChangesNothing) {
  const Model source = fruit();
  const cut::ModelCutter cutter(source);
  Model m = source;
  EXPECT_THROW(cutter.cut({cut::Plane{Vec3(0, 0, 1), 5.0}}, m), Error);
  EXPECT_EQ(m.digest(), source.digest());
}

TEST(ModelCutter, RegionsInsideNoOtherAreCutOnTheirOwn) {
  // A region beside the outer one (as the parts of a divided region are) is its own solid.
  Model m = fruit();
  applyOperation(m, op("add_primitive", {{"shape", "sphere"}, {"name", "outside"}, {"radius", 0.2}, {"center", {3, 0, 0}}, {"hollow_when_cut", true}}));
  const double whole = geometry::signedVolume(*m.region("outside").surface);
  cut::ModelCutter(m).cut({cut::Plane{Vec3(0, 1, 0), 0.0}}, m);
  const Region& outside = m.region("outside");
  EXPECT_TRUE(outside.visible) << "inside no other region, it is filled whatever its hollow flag";
  EXPECT_TRUE(geometry::analyzeTopology(*outside.surface).watertight());
  EXPECT_NEAR(geometry::signedVolume(*outside.surface), 0.5 * whole, 1e-9);
  cut::ModelCutOptions options;
  options.inner = std::vector<std::string>{"nope"};
  EXPECT_THROW(cut::ModelCutter(fruit(), options), Error);
}

}  // namespace

namespace {

TEST(ModelCutter, AHollowFlagSetAfterACutHollowsTheNextCut) {
  // #17 item 7: organ-cut.json's vessels set hollow after its cut changed nothing in the cut
  // explorer. After a filled cut the inner region sits in its parent's cavity, outside the
  // parent's solid, so it was taken for a region beside it and cut filled whatever its flag.
  Model m = fruit();
  applyOperation(m, op("set_flags", {{"region", "seed"}, {"hollow_when_cut", false}}));
  applyOperation(m, op("plane_cut", {{"planes", {{0, 0, 1, -0.5}}}}));  // away from the seed: all stay whole inside
  ASSERT_TRUE(m.region("seed").visible);
  applyOperation(m, op("set_flags", {{"region", "seed"}, {"hollow_when_cut", true}}));
  Model hollow = m;
  cut::ModelCutter(hollow).cut({cut::Plane{Vec3(1, 0, 0), 0.0}}, hollow);
  EXPECT_FALSE(hollow.region("seed").visible) << "hollow: only the cavity wall in the flesh";
  EXPECT_TRUE(geometry::analyzeTopology(*hollow.region("flesh").surface).watertight());
  // Filled, the seed is its own half; either way the flesh keeps half its volume.
  Model filled = m;
  cut::ModelCutOptions fill;
  fill.fillInner = true;
  cut::ModelCutter(filled, fill).cut({cut::Plane{Vec3(1, 0, 0), 0.0}}, filled);
  ASSERT_TRUE(filled.region("seed").visible);
  const double seed = geometry::signedVolume(*m.region("seed").surface);
  EXPECT_NEAR(geometry::signedVolume(*filled.region("seed").surface), 0.5 * seed, 0.01 * seed);
  EXPECT_NEAR(geometry::signedVolume(*hollow.region("flesh").surface), geometry::signedVolume(*filled.region("flesh").surface), 1e-6);
  // The rind keeps less material than the flesh it holds after the first cut: a hollow flesh
  // is still found inside it.
  applyOperation(m, op("set_flags", {{"region", "flesh"}, {"hollow_when_cut", true}}));
  ASSERT_LT(geometry::signedVolume(*m.region("rind").surface), geometry::signedVolume(*m.region("flesh").surface));
  cut::ModelCutter(m).cut({cut::Plane{Vec3(1, 0, 0), 0.0}}, m);
  EXPECT_FALSE(m.region("flesh").visible) << "hollow: only the cavity wall in the rind";
}

TEST(ModelCutter, AHollowFlagSetAfterACutThroughTheSeedHollowsTheNextCut) {
  // The first cut goes through the seed (filled): the seed's probe point must avoid its own cap
  // to be found inside the flesh's hull at the next cut.
  Model m = fruit();
  applyOperation(m, op("set_flags", {{"region", "seed"}, {"hollow_when_cut", false}}));
  applyOperation(m, op("plane_cut", {{"planes", {{0, 0, 1, -0.1}}}}));
  ASSERT_TRUE(m.region("seed").visible);
  const auto& seed = *m.region("seed").surface;
  ASSERT_GT(std::count_if(seed.groups.begin(), seed.groups.end(), [](std::uint32_t g) { return g >= cut::kGroupCap; }), 0) << "the seed has a cap";
  applyOperation(m, op("set_flags", {{"region", "seed"}, {"hollow_when_cut", true}}));
  applyOperation(m, op("plane_cut", {{"planes", {{1, 0, 0, 0}}}}));
  EXPECT_FALSE(m.region("seed").visible) << "hollow: only the cavity wall in the flesh";
  EXPECT_TRUE(geometry::analyzeTopology(*m.region("flesh").surface).watertight());
}

TEST(ModelCutter, CavityWallsStayWallsSoAHollowFlagHoldsForAThirdCut) {
  // Two filled cuts that miss the seed, then the seed set hollow: the third cut, through it,
  // still finds the seed in the flesh's cavity (the walls kept their group through the second
  // cut) and leaves only its cavity wall.
  Model m = fruit();
  applyOperation(m, op("set_flags", {{"region", "seed"}, {"hollow_when_cut", false}}));
  applyOperation(m, op("plane_cut", {{"planes", {{0, 0, 1, -0.5}}}}));
  applyOperation(m, op("plane_cut", {{"planes", {{0, 1, 0, -0.5}}}}));
  ASSERT_TRUE(m.region("seed").visible);
  const auto& flesh = *m.region("flesh").surface;
  ASSERT_EQ(flesh.groups.size(), flesh.triangles.size());
  EXPECT_NE(std::count(flesh.groups.begin(), flesh.groups.end(), std::uint32_t(cut::kGroupInner)), 0) << "the seed's cavity wall is still a wall";
  applyOperation(m, op("set_flags", {{"region", "seed"}, {"hollow_when_cut", true}}));
  applyOperation(m, op("plane_cut", {{"planes", {{1, 0, 0, 0}}}}));
  EXPECT_FALSE(m.region("seed").visible) << "hollow: only the cavity wall in the flesh";
  EXPECT_TRUE(geometry::analyzeTopology(*m.region("flesh").surface).watertight());
}

}  // namespace

// The caps alone (a dragged plane's step) are, region by region, the cap triangles of the full
// cut, in its cap colors; hollow regions are named with their wall color.
TEST(ModelCutter, CapsAloneAreTheFullCutsCapsRegionByRegion) {
  Model source = fruit();
  source.region("flesh").material.color = Color{0.9f, 0.5f, 0.2f, 1.0f};
  const cut::ModelCutter cutter(source);
  cut::ModelCaps caps;
  for (double d : {-0.5, 0.0, 0.25, 0.9}) {
    const std::vector<cut::Plane> planes{{Vec3(0.3, 1.0, -0.2), d}};
    Model full = source;
    cutter.cut(planes, full);
    cutter.cutCaps(planes, caps);
    std::size_t withCaps = 0;
    for (const Region& r : full.regions()) {
      if (!r.visible || !r.surface) continue;
      std::vector<Vec3> expected;
      for (std::size_t t = 0; t < r.surface->triangles.size(); ++t)
        if (r.surface->groups[t] >= cut::kGroupCap)
          for (auto v : r.surface->triangles[t]) expected.push_back(r.surface->positions[v]);
      const auto it = std::find_if(caps.regions.begin(), caps.regions.end(), [&](const auto& c) { return c.region == r.name; });
      if (expected.empty()) {
        EXPECT_TRUE(it == caps.regions.end()) << r.name << " at " << d;
        continue;
      }
      ++withCaps;
      ASSERT_TRUE(it != caps.regions.end()) << r.name << " at " << d;
      std::vector<Vec3> got;
      for (const auto& t : it->caps->triangles)
        for (auto v : t) got.push_back(it->caps->positions[v]);
      EXPECT_EQ(got, expected) << r.name << " at " << d;
      ASSERT_GT(r.groupColors.size(), std::size_t(cut::kGroupCap));
      EXPECT_EQ(it->color.r, r.groupColors[cut::kGroupCap].r) << r.name;
    }
    EXPECT_EQ(caps.regions.size(), withCaps) << d;
    // The seed is hollow when cut: shown as the flesh's cavity wall.
    ASSERT_EQ(caps.hollow.size(), 1u);
    EXPECT_EQ(caps.hollow[0].first, "seed");
    EXPECT_FLOAT_EQ(caps.hollow[0].second.r, 0.9f * 0.55f);
  }
  // The clipped view's model: the seed drawn as the flesh's wall, by its groups too.
  Model clipped = source;
  clipped.region("seed").groupColors = {Color{1, 1, 1, 1}, Color{1, 1, 1, 1}};
  cut::addCaps(caps, clipped);
  EXPECT_FLOAT_EQ(clipped.region("seed").groupColors[1].r, 0.9f * 0.55f);
  EXPECT_TRUE(caps.hidden.empty());
  // A plane that misses: no caps, no throw.
  cutter.cutCaps({{Vec3(0, 1, 0), -5.0}}, caps);
  EXPECT_TRUE(caps.regions.empty());
}
