#include "cutaway/volume/brick_update.h"

#include <gtest/gtest.h>

#include <vector>

using namespace cutaway;
using namespace cutaway::volume;

TEST(BrickUpdate, RewriteVisitsEveryVoxelAtItsWorldCenter) {
  // 10 x 8 x 8 voxels: two bricks along x, the second holding 2 voxels inside the grid.
  ScalarGrid g(Index3(10, 8, 8), 1.0f, GridTransform{Vec3(1, 2, 3), 0.5});
  const std::size_t b = g.brickIndex(1, 0, 0);
  int visits = 0;
  const std::size_t changed = rewriteBrick(g, b, [&](const Vec3& x, float old) {
    ++visits;
    EXPECT_EQ(old, 1.0f);
    return float(x.x());  // world x of the voxel center
  });
  EXPECT_EQ(visits, ScalarGrid::kBrickVoxels);  // voxels past dims included
  EXPECT_EQ(changed, std::size_t(ScalarGrid::kBrickVoxels));  // x from 5 to 8.5: none was 1
  EXPECT_FALSE(g.brickUniform(b));
  EXPECT_EQ(g.get(8, 3, 5), 5.0f);  // 1 + 0.5 * 8
  EXPECT_EQ(g.get(9, 0, 0), 5.5f);
  EXPECT_TRUE(g.brickUniform(g.brickIndex(0, 0, 0)));  // the other brick is untouched
  EXPECT_EQ(g.get(0, 0, 0), 1.0f);
}

TEST(BrickUpdate, RewriteLeavesUnchangedBricksSharedAndCollapsesUniformOnes) {
  ScalarGrid a(Index3(16, 8, 8), 2.0f);
  a.set(3, 4, 5, -1.0f);  // brick 0 allocated
  ScalarGrid snapshot = a;
  ASSERT_TRUE(a.brickShared(0));
  // No value changes: the brick stays shared with the snapshot.
  EXPECT_EQ(rewriteBrick(a, 0, [](const Vec3&, float old) { return old; }), 0u);
  EXPECT_TRUE(a.brickShared(0));
  // A uniform brick rewritten to its own value stays uniform and unallocated.
  EXPECT_EQ(rewriteBrick(a, 1, [](const Vec3&, float old) { return old; }), 0u);
  EXPECT_TRUE(a.brickUniform(1));
  // All voxels to one value: the brick becomes uniform, the snapshot keeps its copy.
  EXPECT_EQ(rewriteBrick(a, 0, [](const Vec3&, float) { return 2.0f; }), 1u);  // only (3, 4, 5) changed
  EXPECT_TRUE(a.brickUniform(0));
  EXPECT_EQ(a.brickValue(0), 2.0f);
  EXPECT_EQ(snapshot.get(3, 4, 5), -1.0f);
  // A uniform brick given differing values gets its own storage.
  EXPECT_EQ(rewriteBrick(a, 1, [](const Vec3& x, float old) { return x.z() < 4 ? -3.0f : old; }), 256u);
  EXPECT_FALSE(a.brickUniform(1));
  EXPECT_EQ(a.get(12, 0, 3), -3.0f);
  EXPECT_EQ(a.get(12, 0, 4), 2.0f);
}

TEST(BrickUpdate, RewriteThatThrowsLeavesTheBrick) {
  ScalarGrid g(Index3(8, 8, 8), 0.5f);
  EXPECT_THROW(rewriteBrick(g, 0, [](const Vec3& x, float) -> float {
                 if (x.z() > 6) throw Error(ErrorCode::Cancelled, "stop");
                 return 9.0f;
               }),
               Error);
  EXPECT_TRUE(g.brickUniform(0));
  EXPECT_EQ(g.get(0, 0, 0), 0.5f);
}

TEST(BrickUpdate, AllBricksInVisitsExactlyTheBricksUnderTheBox) {
  ScalarGrid g(Index3(20, 20, 20), 0.0f);  // 3 x 3 x 3 bricks
  std::vector<std::size_t> seen;
  auto record = [&](std::size_t b) {
    seen.push_back(b);
    return true;
  };
  // Voxels 7..8 along x straddle bricks 0 and 1; 16..30 along y clip to 16..19, brick 2.
  EXPECT_TRUE(allBricksIn(g, Index3(7, 16, 0), Index3(8, 30, 3), record));
  EXPECT_EQ(seen, (std::vector<std::size_t>{g.brickIndex(0, 2, 0), g.brickIndex(1, 2, 0)}));
  // Negative corners clip to 0; x varies fastest.
  seen.clear();
  EXPECT_TRUE(allBricksIn(g, Index3(-5, -5, 8), Index3(8, 7, 8), record));
  EXPECT_EQ(seen, (std::vector<std::size_t>{g.brickIndex(0, 0, 1), g.brickIndex(1, 0, 1)}));
  // A box beside the grid visits nothing.
  seen.clear();
  EXPECT_TRUE(allBricksIn(g, Index3(20, 0, 0), Index3(25, 5, 5), record));
  EXPECT_TRUE(seen.empty());
}

TEST(BrickUpdate, AllBricksInStopsAtTheFirstFalse) {
  ScalarGrid g(Index3(24, 8, 8), 1.0f);  // 3 bricks in a row
  g.set(12, 0, 0, -1.0f);                // brick 1 allocated
  std::vector<std::size_t> seen;
  const bool allUniform = allBricksIn(g, Index3(0, 0, 0), Index3(23, 7, 7), [&](std::size_t b) {
    seen.push_back(b);
    return g.brickUniform(b);
  });
  EXPECT_FALSE(allUniform);
  EXPECT_EQ(seen, (std::vector<std::size_t>{0, 1}));
  EXPECT_TRUE(allBricksIn(g, Index3(16, 0, 0), Index3(23, 7, 7), [&](std::size_t b) { return g.brickUniform(b); }));
}
