// section::cachedSignedDistance: a grid asked for again, or an unedited copy of it, comes from
// the cache with the very values the transform gives; an edited copy is computed anew; the
// cache keeps at most kDistanceCacheVoxels voxels.

#include "cutaway/section/distance_cache.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

#include "cutaway/volume/distance_transform.h"

using namespace cutaway;
using volume::Index3;
using volume::ScalarGrid;

namespace {

ScalarGrid ball(int n, double r) {
  const volume::GridTransform t{Vec3::Constant(-1.0), 2.0 / (n - 1)};
  ScalarGrid g(Index3(n, n, n), float(3 * t.voxelSize), t);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        g.set(i, j, k, std::clamp(float(t.toWorld(Vec3(i, j, k)).norm() - r), -g.background(), g.background()));
  g.compact();
  return g;
}

}  // namespace

TEST(DistanceCache, AnUneditedCopyHitsAndAnEditedOneDoesNot) {
  section::clearDistanceCache();
  const ScalarGrid g = ball(40, 0.6);
  bool hit = true;
  const auto first = section::cachedSignedDistance(g, &hit);
  EXPECT_FALSE(hit);
  EXPECT_EQ(first->values, volume::signedDistanceField(g).values);
  const ScalarGrid copy = g;  // shares every brick
  const auto again = section::cachedSignedDistance(copy, &hit);
  EXPECT_TRUE(hit);
  EXPECT_EQ(again.get(), first.get());
  ScalarGrid edited = g;
  edited.set(20, 20, 20, 0.5f);  // one voxel: a brick of its own now
  const auto other = section::cachedSignedDistance(edited, &hit);
  EXPECT_FALSE(hit);
  EXPECT_EQ(other->values, volume::signedDistanceField(edited).values);
  EXPECT_NE(other->values, first->values);
  // Both are kept (small), so the first still hits.
  section::cachedSignedDistance(g, &hit);
  EXPECT_TRUE(hit);
  section::clearDistanceCache();
  section::cachedSignedDistance(g, &hit);
  EXPECT_FALSE(hit);
}

TEST(DistanceCache, KeepsNoMoreThanItsBudget) {
  section::clearDistanceCache();
  // Three grids of a bit more than a third of the budget each (uniform, so cheap to
  // transform): the oldest goes.
  const int nz = int(section::kDistanceCacheVoxels / 3 / (256 * 256)) + 1;
  std::vector<ScalarGrid> grids;
  for (int i = 0; i < 3; ++i) grids.push_back(ScalarGrid(Index3(256, 256, nz), float(i + 1)));
  ASSERT_GT(3 * grids[0].dims().prod(), long(section::kDistanceCacheVoxels));
  bool hit = false;
  for (const auto& g : grids) section::cachedSignedDistance(g, &hit);
  section::cachedSignedDistance(grids[2], &hit);
  EXPECT_TRUE(hit);
  section::cachedSignedDistance(grids[0], &hit);
  EXPECT_FALSE(hit) << "the oldest entry should have made room";
  section::clearDistanceCache();
}

TEST(DistanceCache, APreparedFieldIsFoundOrWaitedFor) {
  section::clearDistanceCache();
  const ScalarGrid g = ball(48, 0.5);
  section::prepareSignedDistance(g);
  section::prepareSignedDistance(g);  // already on its way: nothing more
  bool hit = false;
  const auto f = section::cachedSignedDistance(g, &hit);
  EXPECT_TRUE(hit);  // computed by the cache's worker (waited for if it was still running)
  EXPECT_EQ(f->values, volume::signedDistanceField(g).values);
  section::clearDistanceCache();
}

TEST(DistanceCache, ThreadsAskingAndPreparingAtOnceGetTheTransformsValues) {
  section::clearDistanceCache();
  const std::vector<ScalarGrid> grids = {ball(24, 0.5), ball(24, 0.3), ball(28, 0.6)};
  std::vector<std::vector<float>> expected;
  for (const auto& g : grids) expected.push_back(volume::signedDistanceField(g).values);
  std::vector<std::thread> threads;
  std::atomic<int> wrong{0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < 3; ++round)
        for (std::size_t i = 0; i < grids.size(); ++i) {
          const std::size_t k = (i + std::size_t(t)) % grids.size();
          if ((t + round) % 2) section::prepareSignedDistance(grids[k]);
          if (section::cachedSignedDistance(grids[k])->values != expected[k]) ++wrong;
        }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(wrong.load(), 0);
  section::clearDistanceCache();
}
