#include "cutaway/geometry/planar.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace cutaway;
using namespace cutaway::geometry;

TEST(Planar, NearestOnSegmentBeyondEachEndAndInTheMiddle) {
  const Vec2 a(1, 1), b(5, 4);  // length 5, direction (0.8, 0.6), normal (-0.6, 0.8)
  // Beyond a: the distance to a itself.
  SegmentNearest n = nearestOnSegment(Vec2(-2, -3), a, b);
  EXPECT_EQ(n.t, 0.0);
  EXPECT_DOUBLE_EQ(n.distance, 5.0);  // (-3, -4) from a
  // Beyond b.
  n = nearestOnSegment(Vec2(8, 8), a, b);
  EXPECT_EQ(n.t, 1.0);
  EXPECT_DOUBLE_EQ(n.distance, 5.0);  // (3, 4) from b
  // Over the middle, 2 along the normal from the midpoint (3, 2.5).
  n = nearestOnSegment(Vec2(3 - 1.2, 2.5 + 1.6), a, b);
  EXPECT_NEAR(n.t, 0.5, 1e-15);
  EXPECT_NEAR(n.distance, 2.0, 1e-14);
  // On the segment.
  n = nearestOnSegment(Vec2(1 + 0.8 * 1.25, 1 + 0.6 * 1.25), a, b);
  EXPECT_NEAR(n.t, 0.25, 1e-15);
  EXPECT_NEAR(n.distance, 0.0, 1e-14);
}

TEST(Planar, NearestOnZeroLengthSegmentIsTheDistanceToItsPoint) {
  const SegmentNearest n = nearestOnSegment(Vec2(3, 4), Vec2(0, 0), Vec2(0, 0));
  EXPECT_EQ(n.t, 0.0);
  EXPECT_EQ(n.distance, 5.0);
}

TEST(Planar, CrossingsOfAConcavePolygon) {
  // A "U": the notch between x = 2 and x = 4 is open from y = 2 up to y = 5.
  const std::vector<Vec2> u = {{0, 0}, {6, 0}, {6, 5}, {4, 5}, {4, 2}, {2, 2}, {2, 5}, {0, 5}};
  std::vector<double> xs;
  appendCrossings(u, 3.0, xs);  // through both arms
  ASSERT_EQ(xs.size(), 4u);
  std::sort(xs.begin(), xs.end());
  EXPECT_EQ(xs, (std::vector<double>{0, 2, 4, 6}));
  xs.clear();
  appendCrossings(u, 1.0, xs);  // below the notch
  std::sort(xs.begin(), xs.end());
  EXPECT_EQ(xs, (std::vector<double>{0, 6}));
  xs.clear();
  appendCrossings(u, 7.0, xs);  // above everything
  EXPECT_TRUE(xs.empty());
  // A slanted edge: (0, 0) -> (4, 8) crosses y = 2 at x = 1.
  xs.clear();
  appendCrossings({{0, 0}, {4, 8}, {8, 0}}, 2.0, xs);
  std::sort(xs.begin(), xs.end());
  EXPECT_EQ(xs, (std::vector<double>{1, 7}));
}

TEST(Planar, CrossingsAtVerticesOnTheLine) {
  std::vector<double> xs;
  // A diamond whose left and right corners lie on the line: each counts once.
  appendCrossings({{0, 0}, {2, -2}, {4, 0}, {2, 2}}, 0.0, xs);
  std::sort(xs.begin(), xs.end());
  EXPECT_EQ(xs, (std::vector<double>{0, 4}));
  // Corners only touching the line: from below not at all, from above twice at one x.
  xs.clear();
  appendCrossings({{0, -2}, {4, -2}, {2, 0}}, 0.0, xs);
  EXPECT_TRUE(xs.empty());
  appendCrossings({{0, 2}, {2, 0}, {4, 2}}, 0.0, xs);
  EXPECT_EQ(xs, (std::vector<double>{2, 2}));
  EXPECT_FALSE(insideEvenOdd(xs, 1));
  EXPECT_FALSE(insideEvenOdd(xs, 3));
}

TEST(Planar, InsideEvenOddOnAConcavePolygon) {
  const std::vector<Vec2> u = {{0, 0}, {6, 0}, {6, 5}, {4, 5}, {4, 2}, {2, 2}, {2, 5}, {0, 5}};
  auto inside = [&](double x, double y) {
    std::vector<double> xs;
    appendCrossings(u, y, xs);
    return insideEvenOdd(xs, x);
  };
  EXPECT_TRUE(inside(1, 3));   // left arm
  EXPECT_FALSE(inside(3, 3));  // in the notch
  EXPECT_TRUE(inside(5, 3));   // right arm
  EXPECT_TRUE(inside(3, 1));   // the base below the notch
  EXPECT_FALSE(inside(-1, 3));
  EXPECT_FALSE(inside(7, 3));
  EXPECT_FALSE(inside(3, 6));
  // Half-open: the left edge x = 0 is inside, the right edge x = 6 is not.
  EXPECT_TRUE(inside(0, 1));
  EXPECT_FALSE(inside(6, 1));
}

TEST(Planar, InsideEvenOddMakesHolesOfNestedLoops) {
  const std::vector<Vec2> outer = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  const std::vector<Vec2> hole = {{3, 3}, {7, 3}, {7, 7}, {3, 7}};
  std::vector<double> xs;
  appendCrossings(outer, 5.0, xs);
  appendCrossings(hole, 5.0, xs);  // any order
  EXPECT_TRUE(insideEvenOdd(xs, 1));
  EXPECT_FALSE(insideEvenOdd(xs, 5));
  EXPECT_TRUE(insideEvenOdd(xs, 8));
  EXPECT_FALSE(insideEvenOdd(xs, 11));
}
