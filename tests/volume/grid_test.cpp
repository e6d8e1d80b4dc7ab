#include "cutaway/volume/grid.h"

#include <gtest/gtest.h>

#include <random>

#include "cutaway/volume/dense_field.h"

using namespace cutaway;
using namespace cutaway::volume;

TEST(Grid, EmptyGridAllocatesNothing) {
  ScalarGrid g(Index3(512, 512, 512), 1.0f);
  EXPECT_EQ(g.brickDims(), Index3(64, 64, 64));
  EXPECT_EQ(g.allocatedBricks(), 0u);
  EXPECT_EQ(g.get(10, 20, 30), 1.0f);
  EXPECT_EQ(g.get(-1, 0, 0), 1.0f);  // outside: background
}

TEST(Grid, SetAndGetAcrossBricksWithNonMultipleDims) {
  LabelGrid g(Index3(17, 9, 33), 0);
  EXPECT_EQ(g.brickDims(), Index3(3, 2, 5));
  for (int k = 0; k < 33; ++k)
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 17; ++i) g.set(i, j, k, std::uint8_t((i + 3 * j + 7 * k) % 251));
  for (int k = 0; k < 33; ++k)
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 17; ++i) ASSERT_EQ(g.get(i, j, k), std::uint8_t((i + 3 * j + 7 * k) % 251));
  EXPECT_THROW(g.set(17, 0, 0, 1), Error);
}

TEST(Grid, GetRowReadsWhatGetReadsAcrossBricksUniformBricksAndOutside) {
  ScalarGrid g(Index3(19, 5, 6), 7.5f);
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 19; ++i)
        if (i < 8 || i > 12) g.set(i, j, k, float(i + 100 * j + 1000 * k));  // bricks 1 of each row stay partly background
  g.setBrickUniform(g.brickIndex(1, 0, 0), -2.0f);
  for (int k = -1; k <= 6; ++k)
    for (int j = -1; j <= 5; ++j)
      for (int i = -10; i <= 20; ++i)
        for (int count : {1, 3, 9, 30}) {
          std::vector<float> row(std::size_t(count), 0.0f);
          g.getRow(i, j, k, count, row.data());
          for (int x = 0; x < count; ++x) ASSERT_EQ(row[std::size_t(x)], g.get(i + x, j, k)) << i << " " << j << " " << k << " count " << count;
        }
}

TEST(Grid, CopyOnWriteSharesUntilWritten) {
  ScalarGrid a(Index3(64, 64, 64), 0.0f);
  for (int i = 0; i < 64; ++i) a.set(i, i, i, float(i));  // 8 bricks on the diagonal
  EXPECT_EQ(a.allocatedBricks(), 8u);
  ScalarGrid snapshot = a;
  const std::size_t b0 = a.brickIndex(0, 0, 0);
  EXPECT_TRUE(a.brickShared(b0));
  a.set(1, 1, 1, 42.0f);
  EXPECT_FALSE(a.brickShared(b0));
  EXPECT_EQ(snapshot.get(1, 1, 1), 1.0f);  // the snapshot keeps the old value
  EXPECT_EQ(a.get(1, 1, 1), 42.0f);
  EXPECT_TRUE(a.brickShared(a.brickIndex(7, 7, 7)));  // untouched bricks stay shared
  EXPECT_FALSE(a == snapshot);
  a.set(1, 1, 1, 1.0f);
  EXPECT_TRUE(a == snapshot);
  Digest da, ds;
  a.digest(da);
  snapshot.digest(ds);
  EXPECT_EQ(da.result(), ds.result());
}

TEST(Grid, CompactReleasesUniformBricksWithoutChangingValues) {
  ScalarGrid g(Index3(32, 32, 32), 0.0f);
  Digest before;
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i) g.set(i, j, k, 5.0f);  // one whole brick of 5
  g.set(20, 20, 20, 3.0f);
  g.digest(before);
  EXPECT_EQ(g.allocatedBricks(), 2u);
  EXPECT_EQ(g.compact(), 1u);
  EXPECT_EQ(g.allocatedBricks(), 1u);
  EXPECT_EQ(g.get(3, 3, 3), 5.0f);
  Digest after;
  g.digest(after);
  EXPECT_EQ(before.result(), after.result());
}

TEST(Grid, TransformAndTrilinearSample) {
  GridTransform t{Vec3(-1, -1, -1), 0.5};
  ScalarGrid g(Index3(5, 5, 5), 0.0f, t);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i) g.set(i, j, k, float(i));  // value = voxel x
  EXPECT_EQ(t.toWorld(Vec3(2, 2, 2)), Vec3(0, 0, 0));
  EXPECT_EQ(t.toVoxel(Vec3(1, 1, 1)), Vec3(4, 4, 4));
  EXPECT_NEAR(g.sample(Vec3(0.1, 0.0, 0.0)), 2.2, 1e-12);  // linear in x
  auto b = g.bounds();
  EXPECT_EQ(b.lo, Vec3(-1, -1, -1));
  EXPECT_EQ(b.hi, Vec3(1, 1, 1));
}

TEST(Grid, RejectsBadResolution) {
  EXPECT_THROW(ScalarGrid(Index3(513, 4, 4), 0.0f), Error);
  EXPECT_THROW(ScalarGrid(Index3(0, 4, 4), 0.0f), Error);
  EXPECT_THROW(ScalarGrid(Index3(4, 4, 4), 0.0f, GridTransform{Vec3::Zero(), 0.0}), Error);
}

// sample() reads a cell inside one brick through one slot; it must give the literal sum of
// the eight corners' get() (same order, same skips) bit for bit, across brick borders, at the
// grid's edge and outside, with uniform and allocated bricks.
TEST(Grid, SampleEqualsTheLiteralTrilinearSum) {
  GridTransform t{Vec3(-0.3, 0.2, -1.1), 0.07};
  ScalarGrid g(Index3(21, 17, 12), 0.25f, t);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> value(-1.f, 1.f);
  for (int k = 0; k < 12; ++k)
    for (int j = 0; j < 17; ++j)
      for (int i = 0; i < 21; ++i)
        if (i >= 8 && i < 16) g.set(i, j, k, value(rng));  // bricks along x: uniform, allocated, uniform
  g.compact();
  ASSERT_GT(g.allocatedBricks(), 0u);
  ASSERT_LT(g.allocatedBricks(), g.brickCount());
  std::uniform_real_distribution<double> u(-2.0, 24.0);
  for (int n = 0; n < 20000; ++n) {
    const Vec3 voxel(u(rng), u(rng) * 0.8, u(rng) * 0.6);
    const Vec3 world = t.toWorld(voxel);
    const Vec3 v = t.toVoxel(world);
    const Vec3 f = v.array().floor();
    const Vec3 w = v - f;
    double literal = 0;
    for (int c = 0; c < 8; ++c) {
      const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
      const double weight = (dx ? w.x() : 1 - w.x()) * (dy ? w.y() : 1 - w.y()) * (dz ? w.z() : 1 - w.z());
      if (weight != 0) literal += weight * double(g.get(int(f.x()) + dx, int(f.y()) + dy, int(f.z()) + dz));
    }
    ASSERT_EQ(g.sample(world), literal) << "at voxel " << voxel.transpose();
    ASSERT_EQ(g.interpolate(f.cast<int>(), w), literal);
  }
}

TEST(Grid, ToDenseHoldsEveryVoxelsValue) {
  // Dims not a multiple of the brick size; uniform bricks of two values and written ones.
  ScalarGrid g(Index3(21, 13, 10), 2.0f);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> x(0, 20), y(0, 12), z(0, 9);
  for (int n = 0; n < 300; ++n) g.set(x(rng), y(rng), z(rng), float(n) - 150.0f);
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 8; ++j)
      for (int i = 8; i < 16; ++i) g.set(i, j, k, -1.0f);
  g.compact();
  ASSERT_LT(g.allocatedBricks(), g.brickCount());
  const DenseField f = toDense(g);
  ASSERT_EQ(f.values.size(), std::size_t(21 * 13 * 10));
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 13; ++j)
      for (int i = 0; i < 21; ++i) ASSERT_EQ(f.at(i, j, k), g.get(i, j, k)) << i << " " << j << " " << k;
}
