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
