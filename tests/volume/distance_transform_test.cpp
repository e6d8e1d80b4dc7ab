// Exact Euclidean distance transform: brute force agreement, signed distances of a ball.

#include "cutaway/volume/distance_transform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace cutaway;
using volume::DenseField;
using volume::DistanceTransform;
using volume::Index3;

namespace {

std::size_t at(const Index3& d, int i, int j, int k) { return std::size_t(i) + std::size_t(d.x()) * (j + std::size_t(d.y()) * k); }

// Squared distance to the nearest feature by trying every pair.
std::vector<float> bruteForce(const Index3& d, const std::vector<std::uint8_t>& feature) {
  std::vector<float> out(feature.size(), volume::kNoFeature);
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i)
        for (int c = 0; c < d.z(); ++c)
          for (int b = 0; b < d.y(); ++b)
            for (int a = 0; a < d.x(); ++a)
              if (feature[at(d, a, b, c)])
                out[at(d, i, j, k)] = std::min(out[at(d, i, j, k)], float((i - a) * (i - a) + (j - b) * (j - b) + (k - c) * (k - c)));
  return out;
}

}  // namespace

TEST(DistanceTransform, MatchesBruteForceOnRandomFeatures) {
  std::mt19937 rng(7);
  // Widths past one block of 16 lines and odd sizes test the gathered y and z passes.
  for (const Index3 d : {Index3(13, 7, 11), Index3(37, 5, 9), Index3(1, 1, 20), Index3(20, 19, 1)}) {
    for (const double density : {0.002, 0.02, 0.3}) {
      std::vector<std::uint8_t> feature(std::size_t(d.prod()));
      std::bernoulli_distribution pick(density);
      for (auto& f : feature) f = pick(rng);
      feature[std::size_t(rng() % feature.size())] = 1;  // at least one
      std::vector<float> out(feature.size());
      DistanceTransform().squaredDistance(d, feature.data(), out.data());
      const auto expected = bruteForce(d, feature);
      for (std::size_t n = 0; n < out.size(); ++n) ASSERT_EQ(out[n], expected[n]) << "voxel " << n << " of " << d.transpose();
    }
  }
}

TEST(DistanceTransform, NoFeatureLeavesEveryVoxelFar) {
  const Index3 d(9, 8, 7);
  std::vector<std::uint8_t> feature(std::size_t(d.prod()), 0);
  std::vector<float> out(feature.size());
  DistanceTransform().squaredDistance(d, feature.data(), out.data());
  for (float v : out) EXPECT_GE(v, volume::kNoFeature);
}

TEST(DistanceTransform, ReusedObjectGivesTheSameResult) {
  const Index3 d(40, 30, 20);
  std::vector<std::uint8_t> feature(std::size_t(d.prod()), 0);
  feature[at(d, 3, 4, 5)] = feature[at(d, 30, 20, 10)] = 1;
  DistanceTransform t;
  std::vector<float> a(feature.size()), b(feature.size());
  t.squaredDistance(d, feature.data(), a.data());
  t.squaredDistance(d, feature.data(), b.data());
  EXPECT_EQ(a, b);
  EXPECT_EQ(a[at(d, 3, 4, 5)], 0.0f);
  EXPECT_EQ(a[at(d, 0, 0, 0)], 9.0f + 16.0f + 25.0f);
}

TEST(DistanceTransform, SignedDistanceOfABallIsWithinHalfAVoxel) {
  const int n = 48;
  const Index3 d(n, n, n);
  const double h = 0.1, r = 1.7;
  const Vec3 c = Vec3::Constant(0.5 * (n - 1) * h + 0.013);
  std::vector<std::uint8_t> inside(std::size_t(d.prod()));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) inside[at(d, i, j, k)] = (Vec3(i, j, k) * h - c).norm() < r;
  std::vector<float> out(inside.size());
  DistanceTransform().signedDistance(d, inside.data(), h, out.data());
  double worst = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double exact = (Vec3(i, j, k) * h - c).norm() - r;
        const float v = out[at(d, i, j, k)];
        EXPECT_EQ(v < 0, exact < 0);
        worst = std::max(worst, std::abs(v - exact));
      }
  // A voxelized sphere's boundary is within half a voxel diagonal of the true one.
  EXPECT_LT(worst, 0.9 * h);
}

TEST(DistanceTransform, SignedDistanceFieldKeepsTheGridsBandValues) {
  const int n = 40;
  const double h = 0.05, r = 0.6;
  volume::ScalarGrid g(Index3(n, n, n), 10.0f, {Vec3::Zero(), h});
  const Vec3 c = Vec3::Constant(0.5 * (n - 1) * h);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double e = (Vec3(i, j, k) * h - c).norm() - r;
        g.set(i, j, k, float(std::clamp(e, -3 * h, 3 * h)));  // a narrow band, clamped like sketched volumes
      }
  const DenseField f = volume::signedDistanceField(g);
  double worst = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) worst = std::max(worst, std::abs(f.at(i, j, k) - ((Vec3(i, j, k) * h - c).norm() - r)));
  EXPECT_LT(worst, 0.9 * h);  // everywhere, deep inside and far outside the band too
  // At the ball's center the distance peaks; its 8 voxels lie sqrt(3)/2 voxels from it.
  EXPECT_NEAR(f.sample(c), -r, 1.5 * h);
  // Off the band the transform's distances step with the voxels: a rougher gradient.
  EXPECT_NEAR(f.gradient(c + Vec3(0.3, 0, 0)).x(), 1.0, 0.15);
}

TEST(DistanceTransform, SignedDistanceFieldIsTheMasksTransformWithTheBandKept) {
  // The field's own values are the mask (< 0 inside; 0 and NaN outside), read as the row pass
  // goes: the same as the byte mask's transform, with the grid's values kept within the band.
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> value(-0.3f, 0.3f);
  const double h = 0.1;
  for (const Index3 d : {Index3(21, 17, 19), Index3(33, 1, 7), Index3(5, 40, 3)}) {
    volume::ScalarGrid g(d, 1.0f, {Vec3::Zero(), h});
    std::vector<std::uint8_t> inside(std::size_t(d.prod()));
    for (int k = 0; k < d.z(); ++k)
      for (int j = 0; j < d.y(); ++j)
        for (int i = 0; i < d.x(); ++i) {
          const float v = (i + j + k) % 13 == 0 ? 0.0f : (i * j) % 17 == 5 ? std::nanf("") : value(rng);
          g.set(i, j, k, v);
          inside[at(d, i, j, k)] = v < 0;
        }
    std::vector<float> expected(inside.size());
    DistanceTransform().signedDistance(d, inside.data(), h, expected.data());
    const DenseField f = volume::signedDistanceField(g);
    const float keep = float(1.5 * h);
    for (int k = 0; k < d.z(); ++k)
      for (int j = 0; j < d.y(); ++j)
        for (int i = 0; i < d.x(); ++i) {
          const float v = g.get(i, j, k);
          const float want = std::abs(v) < keep ? v : expected[at(d, i, j, k)];
          ASSERT_EQ(f.at(i, j, k), want) << i << " " << j << " " << k << " of " << d.transpose();
        }
  }
}
