#include "cutaway/geometry/bilinear.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace cutaway;
using namespace cutaway::geometry;

namespace {
// 3 x 2 nodes at origin (1, 2), cell 0.5: f(i, j) = 10 * j + i * i (not bilinear itself, so
// midpoints show the interpolation).
const std::vector<double> kValues = {0, 1, 4, 10, 11, 14};
const Vec2 kOrigin(1, 2);
double sample(double x, double y, double outside = -7) { return sampleBilinear(kValues, 3, 2, kOrigin, 0.5, Vec2(x, y), outside); }
}  // namespace

TEST(Bilinear, NodesGiveTheirValues) {
  EXPECT_EQ(sample(1.0, 2.0), 0.0);
  EXPECT_EQ(sample(1.5, 2.0), 1.0);
  EXPECT_EQ(sample(2.0, 2.0), 4.0);  // far x edge
  EXPECT_EQ(sample(1.0, 2.5), 10.0);
  EXPECT_EQ(sample(1.5, 2.5), 11.0);
  EXPECT_EQ(sample(2.0, 2.5), 14.0);  // far corner
}

TEST(Bilinear, MidpointsInterpolate) {
  EXPECT_DOUBLE_EQ(sample(1.25, 2.0), 0.5);    // edge midpoint: (0 + 1) / 2
  EXPECT_DOUBLE_EQ(sample(1.75, 2.5), 12.5);   // (11 + 14) / 2
  EXPECT_DOUBLE_EQ(sample(1.0, 2.25), 5.0);    // (0 + 10) / 2
  EXPECT_DOUBLE_EQ(sample(1.25, 2.25), 5.5);   // cell center: (0 + 1 + 10 + 11) / 4
  EXPECT_DOUBLE_EQ(sample(1.75, 2.25), 7.5);   // (1 + 4 + 11 + 14) / 4
  EXPECT_DOUBLE_EQ(sample(1.125, 2.375), 7.75);  // t = (0.25, 0.75): 0.25 * (0.25 * 1) + 0.75 * (0.75 * 10 + 0.25 * 11)
}

TEST(Bilinear, OutsideTheNodesGivesTheOutsideValue) {
  EXPECT_EQ(sample(0.99, 2.2), -7.0);
  EXPECT_EQ(sample(2.01, 2.2), -7.0);
  EXPECT_EQ(sample(1.2, 1.99), -7.0);
  EXPECT_EQ(sample(1.2, 2.51), -7.0);
  EXPECT_EQ(sample(std::nan(""), 2.2), -7.0);
  // Fewer than two nodes along an axis: nothing to interpolate.
  EXPECT_EQ(sampleBilinear(kValues, 3, 1, kOrigin, 0.5, Vec2(1, 2), 3.0), 3.0);
  EXPECT_EQ(sampleBilinear(kValues, 1, 2, kOrigin, 0.5, Vec2(1, 2), 3.0), 3.0);
}
