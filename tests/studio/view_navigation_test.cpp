// Mouse navigation and the eased automatic-rotation animation.

#include "view_navigation.h"

#include <gtest/gtest.h>

namespace cutaway::studio {
namespace {

geometry::Camera camera() {
  geometry::Camera c;
  c.eye = Vec3(0, 0, 5);
  c.width = 800;
  c.height = 600;
  return c;
}

TEST(ViewNavigation, OrbitTurnsAroundTheTargetKeepingTheDistance) {
  geometry::Camera c = camera();
  orbit(c, 225, 0);  // 0.4 degrees per pixel: a quarter turn
  EXPECT_NEAR((c.eye - c.target).norm(), 5.0, 1e-12);
  EXPECT_NEAR(c.forward().dot(Vec3(0, 0, -1)), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(c.forward().x()), 1.0, 1e-9);
  orbit(c, 0, 100);
  EXPECT_NEAR((c.eye - c.target).norm(), 5.0, 1e-12);
  EXPECT_NEAR(c.up.dot(c.forward()), 0.0, 1e-9);
  EXPECT_NO_THROW(c.validate());
}

TEST(ViewNavigation, PanMovesThePointUnderTheCursorWithIt) {
  geometry::Camera c = camera();
  const Vec3 p(0.3, -0.2, 0.0);  // on the target's depth
  const Vec3 before = c.project(p);
  pan(c, 40, -25);
  const Vec3 after = c.project(p);
  EXPECT_NEAR(after.x() - before.x(), 40, 1e-6);
  EXPECT_NEAR(after.y() - before.y(), -25, 1e-6);
}

TEST(ViewNavigation, ZoomStepsAreInverseOfEachOther) {
  geometry::Camera c = camera();
  zoom(c, 3);
  EXPECT_NEAR((c.eye - c.target).norm(), 5.0 * std::pow(0.88, 3), 1e-9);
  zoom(c, -3);
  EXPECT_NEAR((c.eye - c.target).norm(), 5.0, 1e-9);
  c.projection = geometry::Projection::Orthographic;
  zoom(c, 1);
  EXPECT_NEAR(c.orthoHeight, 2.0 * 0.88, 1e-12);
}

TEST(ViewNavigation, FrameBoxShowsEveryCorner) {
  geometry::Camera c = camera();
  orbit(c, 60, 40);
  const Vec3 lo(3, 4, -2), hi(5, 7, 1);
  frameBox(c, lo, hi);
  for (int i = 0; i < 8; ++i) {
    const Vec3 p((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
    const Vec3 s = c.project(p);
    EXPECT_GT(s.x(), 0);
    EXPECT_LT(s.x(), c.width);
    EXPECT_GT(s.y(), 0);
    EXPECT_LT(s.y(), c.height);
    EXPECT_GT(s.z(), 0);
    EXPECT_LT(s.z(), 1);
  }
  EXPECT_TRUE(c.target.isApprox(Vec3(4, 5.5, -0.5)));
}

TEST(ViewNavigation, InterpolationEndsExactlyAndStaysAValidCamera) {
  geometry::Camera a = camera(), b = camera();
  b.eye = Vec3(4, 0, 0);
  b.target = Vec3(1, 0, 0);
  b.up = Vec3(0, 0, 1);
  EXPECT_EQ(interpolateCamera(a, b, 0), a);
  EXPECT_EQ(interpolateCamera(a, b, 1), b);
  for (double t = 0.05; t < 1; t += 0.1) {
    const geometry::Camera c = interpolateCamera(a, b, t);
    EXPECT_NO_THROW(c.validate());
    EXPECT_NEAR(c.up.norm(), 1.0, 1e-9);
    EXPECT_NEAR(c.up.dot(c.forward()), 0.0, 1e-9);
    const double d = (c.eye - c.target).norm();
    EXPECT_GE(d, 3.0 - 1e-9);
    EXPECT_LE(d, 5.0 + 1e-9);
  }
}

TEST(ViewNavigation, EaseInOutIsMonotoneWithFlatEnds) {
  EXPECT_EQ(easeInOut(0), 0);
  EXPECT_EQ(easeInOut(1), 1);
  EXPECT_NEAR(easeInOut(0.5), 0.5, 1e-12);
  EXPECT_LT(easeInOut(0.01), 0.001);  // slow start
  EXPECT_GT(easeInOut(0.99), 0.999);  // slow finish
  for (double t = 0; t < 1; t += 0.01) EXPECT_LE(easeInOut(t), easeInOut(t + 0.01));
}

TEST(ViewNavigation, AnimationTakesHalfASecondAndLandsOnTheTarget) {
  geometry::Camera a = camera(), b = camera();
  b.eye = Vec3(5, 0, 0);
  CameraAnimation anim;
  anim.start(a, b, 10.0);
  EXPECT_TRUE(anim.active());
  const geometry::Camera mid = anim.at(10.25);
  EXPECT_TRUE(anim.active());
  EXPECT_FALSE(mid.eye.isApprox(a.eye));
  EXPECT_FALSE(mid.eye.isApprox(b.eye));
  EXPECT_EQ(anim.at(10.5), b);
  EXPECT_FALSE(anim.active());
}

}  // namespace
}  // namespace cutaway::studio
