// Mouse navigation and the eased automatic-rotation animation.

#include "view_navigation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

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

TEST(ViewNavigation, TurntableOrbitNeverRollsAndStopsShortOfThePoles) {
  geometry::Camera c = camera();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> px(-300, 300);
  for (int i = 0; i < 200; ++i) {
    orbit(c, px(rng), px(rng));
    EXPECT_NEAR((c.eye - c.target).norm(), 5.0, 1e-9);
    const Vec3 right = c.forward().cross(c.up);
    EXPECT_NEAR(right.y(), 0.0, 1e-9) << "the view rolled at drag " << i;  // the screen's x stays level
    EXPECT_GT(c.up.y(), 0.0);                                               // and +y stays up the screen
    EXPECT_LT(std::abs(c.forward().y()), std::sin(89.5 * M_PI / 180));      // never over a pole
    EXPECT_NO_THROW(c.validate());
  }
  // A rolled view (the trackball's, or a document's) is levelled by the next turntable drag.
  geometry::Camera rolled = camera();
  rolled.up = Vec3(0.67, 0.01, -0.75).normalized();
  rolled.up = (rolled.up - rolled.up.dot(rolled.forward()) * rolled.forward()).normalized();
  orbit(rolled, 1, 0);
  EXPECT_NEAR(rolled.forward().cross(rolled.up).y(), 0.0, 1e-9);
  // The trackball still turns about the view's own axes.
  geometry::Camera t = camera();
  orbit(t, 0, 300, OrbitMode::Trackball);  // 120 degrees: over the top
  EXPECT_LT(t.up.y(), 0.0);
}

TEST(ViewNavigation, PresetsLookAlongTheirAxesWithYUpAndFrameTheBox) {
  const Vec3 lo(-1, -0.5, -0.2), hi(2, 1.5, 0.4);
  for (ViewPreset p : {ViewPreset::Front, ViewPreset::Back, ViewPreset::Left, ViewPreset::Right, ViewPreset::Top, ViewPreset::Bottom,
                       ViewPreset::Iso}) {
    geometry::Camera c = camera();
    orbit(c, 77, 31, OrbitMode::Trackball);
    viewPreset(c, p, lo, hi);
    EXPECT_NEAR(c.forward().dot(-presetDirection(p)), 1.0, 1e-9);
    EXPECT_NEAR(c.up.dot(c.forward()), 0.0, 1e-9);
    if (p == ViewPreset::Top) EXPECT_NEAR(c.up.z(), -1.0, 1e-9);
    else if (p == ViewPreset::Bottom) EXPECT_NEAR(c.up.z(), 1.0, 1e-9);
    else EXPECT_GT(c.up.y(), 0.5);
    for (int k = 0; k < 8; ++k) {
      const Vec3 corner((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
      const Vec3 s = c.project(corner);
      EXPECT_TRUE(s.x() >= 0 && s.x() <= c.width && s.y() >= 0 && s.y() <= c.height) << "corner " << k;
    }
  }
  // An empty box keeps the target and distance.
  geometry::Camera c = camera();
  viewPreset(c, ViewPreset::Right, Vec3::Constant(1), Vec3::Constant(-1));
  EXPECT_NEAR((c.eye - c.target).norm(), 5.0, 1e-12);
  EXPECT_NEAR(c.eye.x() - c.target.x(), 5.0, 1e-12);
}

}  // namespace
}  // namespace cutaway::studio
