// Closest points on triangles against dense sampling, degenerate triangles included.

#include "cutaway/geometry/closest_point.h"

#include <gtest/gtest.h>

#include <random>

using namespace cutaway;

namespace {
// The nearest of many points spread over the triangle (barycentric grid).
double sampledDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  double best = 1e300;
  const int n = 200;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const Vec3 q = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
      best = std::min(best, (q - p).norm());
    }
  return best;
}
}  // namespace

TEST(ClosestPoint, MatchesSamplingOnRandomTriangles) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int t = 0; t < 60; ++t) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng)), p(2 * u(rng), 2 * u(rng), 2 * u(rng));
    const Vec3 q = geometry::closestPointOnTriangle(p, a, b, c);
    const double d = (q - p).norm(), sampled = sampledDistance(p, a, b, c);
    EXPECT_LE(d, sampled + 1e-12);
    EXPECT_GT(d, sampled - 0.02) << "a sample grid of 200 per side is within 0.02 of any point";
  }
}

TEST(ClosestPoint, DegenerateTrianglesGiveAPointOfTheirSides) {
  const Vec3 o(0, 0, 0), x(1, 0, 0);
  // Two equal corners: the segment o-x.
  Vec3 q = geometry::closestPointOnTriangle(Vec3(0.5, 1, 0), o, o, x);
  ASSERT_TRUE(q.allFinite());
  EXPECT_NEAR((q - Vec3(0.5, 0, 0)).norm(), 0, 1e-12);
  // Collinear corners and a single point.
  q = geometry::closestPointOnTriangle(Vec3(2, 1, 0), o, Vec3(0.5, 0, 0), x);
  EXPECT_NEAR((q - x).norm(), 0, 1e-12);
  q = geometry::closestPointOnTriangle(Vec3(0, 0, 3), x, x, x);
  EXPECT_EQ(q, x);
}
