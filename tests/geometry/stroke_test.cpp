#include "cutaway/geometry/stroke.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cutaway/error.h"
#include "fixtures/sketch_fixtures.h"

using namespace cutaway;
using namespace cutaway::geometry;

namespace {
Stroke circleStroke(double r, int n, bool closed) {
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) p.emplace_back(100 + r * std::cos(2 * M_PI * i / n), 100 + r * std::sin(2 * M_PI * i / n));
  return Stroke(p, closed);
}
}  // namespace

TEST(Stroke, ResampleGivesEvenSpacingAndKeepsEnds) {
  Stroke s({{0, 0}, {10, 0}, {10, 7}}, false);
  Stroke r = s.resampled(1.0);
  EXPECT_EQ(r.points().front(), Vec2(0, 0));
  EXPECT_EQ(r.points().back(), Vec2(10, 7));
  EXPECT_EQ(r.size(), 18u);
  for (std::size_t i = 1; i + 1 < r.size(); ++i) EXPECT_NEAR((r.points()[i] - r.points()[i - 1]).norm(), 1.0, 0.3);
  EXPECT_NEAR(r.length(), 17.0, 0.5);
}

TEST(Stroke, ResampleClosedStrokeKeepsPerimeter) {
  Stroke c = circleStroke(50, 400, true);
  Stroke r = c.resampled(5.0);
  EXPECT_NEAR(r.length(), 2 * M_PI * 50, 1.0);
  EXPECT_NEAR(double(r.size()), 2 * M_PI * 50 / 5.0, 2.0);
}

TEST(Stroke, ResamplingAnAstronomicallyLongStrokeIsRefusedNotLoopedOver) {
  // Found by the replay fuzzing: far from the start, t += spacing stopped changing t.
  const Stroke far({{1e-12, 1.35e30}, {2, 2}, {300, 300}});
  try {
    (void)far.resampled(2.0);
    FAIL() << "resampled";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidStroke);
    EXPECT_NE(std::string(e.what()).find("too long to resample"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Stroke({{0, 0}, {1e6, 0}}).resampled(1.0).size(), 1000001u) << "a million pixels at 1 px is the limit";
}

TEST(Stroke, SmoothingShrinksNoiseButKeepsOpenEnds) {
  std::vector<Vec2> p;
  for (int i = 0; i <= 100; ++i) p.emplace_back(i, (i % 2) ? 1.0 : -1.0);
  Stroke s(p, false);
  Stroke m = s.smoothed(3);
  EXPECT_EQ(m.points().front(), p.front());
  EXPECT_EQ(m.points().back(), p.back());
  for (std::size_t i = 5; i < 95; ++i) EXPECT_LT(std::abs(m.points()[i].y()), 0.2);
}

TEST(Stroke, ClosedDetection) {
  Stroke c = circleStroke(50, 60, false);  // ends 5 px apart
  EXPECT_TRUE(c.looksClosed());
  Stroke line({{0, 0}, {100, 0}, {200, 10}}, false);
  EXPECT_FALSE(line.looksClosed());
}

TEST(Stroke, SelfIntersection) {
  EXPECT_FALSE(circleStroke(50, 60, true).selfIntersects());
  Stroke figure8({{0, 0}, {10, 10}, {20, 0}, {20, 10}, {10, 0}}, false);
  EXPECT_TRUE(figure8.selfIntersects());
  Stroke bowtie({{0, 0}, {10, 10}, {10, 0}, {0, 10}}, true);
  EXPECT_TRUE(bowtie.selfIntersects());
}

TEST(Stroke, EndCornerAndItsSide) {
  std::vector<Vec2> p;
  for (int i = 0; i <= 100; ++i) p.emplace_back(i * 2.0, 100.0);  // rightward
  std::vector<Vec2> up = p, down = p;
  for (int i = 1; i <= 15; ++i) {
    up.emplace_back(200.0, 100.0 - 2.0 * i);    // screen up = left turn when heading right
    down.emplace_back(200.0, 100.0 + 2.0 * i);  // screen down = right turn
  }
  auto cu = Stroke(up).endCorner();
  auto cd = Stroke(down).endCorner();
  ASSERT_TRUE(cu.has_value());
  ASSERT_TRUE(cd.has_value());
  EXPECT_NEAR(cu->angleDeg, 90.0, 15.0);
  EXPECT_EQ(cu->side, +1);
  EXPECT_EQ(cd->side, -1);
  EXPECT_NEAR(cu->tail.y(), -1.0, 1e-6);
  EXPECT_FALSE(Stroke(p).endCorner().has_value());
  EXPECT_FALSE(circleStroke(80, 200, false).endCorner().has_value());
}

TEST(Stroke, SignedAreaAndDirection) {
  Stroke sq({{0, 0}, {10, 0}, {10, 10}, {0, 10}}, true);
  EXPECT_DOUBLE_EQ(sq.signedArea(), 100.0);
  EXPECT_EQ(Stroke({{0, 0}, {3, 4}}).direction(), Vec2(0.6, 0.8));
}

TEST(Stroke, ValidateRejectsBadStrokes) {
  EXPECT_THROW(Stroke().validate(), Error);
  EXPECT_THROW(Stroke({{1, 1}}).validate(), Error);
  EXPECT_THROW(Stroke({{1, 1}, {1, 1}}).validate(), Error);
  EXPECT_THROW(Stroke({{1, 1}, {std::nan(""), 1}}).validate(), Error);
  try {
    Stroke({{0, 0}, {1, std::numeric_limits<double>::infinity()}}).validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidStroke);
    EXPECT_NE(std::string(e.what()).find("point 1"), std::string::npos);
  }
  EXPECT_NO_THROW(Stroke({{0, 0}, {1, 1}}).validate());
  EXPECT_THROW(Stroke({{0, 0}, {1, 1}}).resampled(0.0), Error);
}

namespace {
// The area the loop of a drawn circle should enclose (fixtures::handDrawnCircle).
double expectedArea(double r, double driftPx) { return M_PI * r * r + 4 * r * driftPx * std::cos(0.1); }
}  // namespace

TEST(CloseLoop, CirclesDrawnPastTheirStartAreTrimmedToTheLoop) {
  // Overshoots of 10 to 90 px on a circle of 628 px, ending outside, on or inside the start.
  for (double overshoot : {10.0, 28.0, 50.0, 90.0})
    for (double drift : {-6.0, 0.0, 6.0})
      for (double hesitate : {0.0, 12.0}) {
        SCOPED_TRACE(testing::Message() << "overshoot " << overshoot << " drift " << drift << " hesitate " << hesitate);
        const Stroke drawn(fixtures::handDrawnCircle(100, overshoot, drift, hesitate));
        // Trimmed when it would be refused as it is: past the crossing 20 px along, or hesitating.
        const bool crosses = Stroke(drawn.points(), true).selfIntersects();
        EXPECT_TRUE(crosses || (overshoot < 20 && hesitate == 0));
        const ClosedLoop c = closeLoop(drawn);
        EXPECT_EQ(c.trimmed, crosses);
        EXPECT_FALSE(c.crossing.has_value());
        EXPECT_FALSE(c.loop.selfIntersects());
        EXPECT_TRUE(c.loop.closed());
        EXPECT_NEAR(std::abs(c.loop.signedArea()), expectedArea(100, drift), 0.02 * expectedArea(100, drift));
      }
}

TEST(CloseLoop, LoopsThatCrossNothingStayAsDrawn) {
  // Stopping 5 to 40 px short of the start: the gap closes with a straight segment.
  for (double gap : {5.0, 20.0, 40.0}) {
    const Stroke drawn(fixtures::handDrawnCircle(100, -gap, 3.0));
    const ClosedLoop c = closeLoop(drawn);
    EXPECT_FALSE(c.trimmed);
    EXPECT_FALSE(c.crossing.has_value());
    EXPECT_EQ(c.loop.points(), drawn.points());
    EXPECT_NEAR(std::abs(c.loop.signedArea()), expectedArea(100, 3.0), 0.01 * expectedArea(100, 3.0));
  }
}

TEST(CloseLoop, AStrokeCrossingItselfInTheMiddleIsRefusedWithTheCrossing) {
  // A figure eight crosses itself at its center, halfway along: no overshoot to trim.
  const ClosedLoop eight = closeLoop(Stroke(fixtures::figureEight(80)));
  ASSERT_TRUE(eight.crossing.has_value());
  EXPECT_LT((*eight.crossing - Vec2(200, 200)).norm(), 3.0);
  EXPECT_FALSE(eight.trimmed);
  // A circle with a small knot drawn into its far side, closed cleanly.
  std::vector<Vec2> knot;
  for (int i = 0; i < 200; ++i) {
    const double a = 2 * M_PI * i / 200;
    knot.emplace_back(200 + 100 * std::cos(a), 200 - 100 * std::sin(a));
    if (i == 100)  // at (100, 200): a loop of radius 15 outside the circle and back
      for (int k = 1; k < 24; ++k) knot.emplace_back(100 - 15 + 15 * std::cos(2 * M_PI * k / 24) - 3, 200 + 15 * std::sin(2 * M_PI * k / 24));
  }
  const ClosedLoop c = closeLoop(Stroke(knot, true));
  ASSERT_TRUE(c.crossing.has_value());
  EXPECT_LT((*c.crossing - Vec2(100, 200)).norm(), 20.0);
  // Two full turns are no overshoot either.
  const ClosedLoop twice = closeLoop(Stroke(fixtures::handDrawnCircle(100, 628, 10)));
  EXPECT_TRUE(twice.crossing.has_value());
}

TEST(CloseLoop, RepeatedPointsAreNoCrossing) {
  // Every point twice (a script or a tablet that repeats samples): the same loop.
  std::vector<Vec2> twice;
  for (const Vec2& q : fixtures::handDrawnCircle(100, -10)) twice.insert(twice.end(), {q, q});
  const ClosedLoop c = closeLoop(Stroke(twice));
  EXPECT_FALSE(c.crossing.has_value());
  EXPECT_FALSE(c.trimmed);
  EXPECT_EQ(c.loop.size(), twice.size() / 2);
}

TEST(CloseLoop, KnotsAndSmallLobesAreRefusedAndTheRemainingCrossingIsNamed) {
  // A circle with a knot drawn a quarter of the way along (a loop of radius 8 px around a point
  // of the path, crossing it before and after): a real crossing, not a hesitation at an end.
  auto withKnot = [](double overshoot, double atFraction) {
    std::vector<Vec2> p;
    const std::vector<Vec2> c = fixtures::handDrawnCircle(100, overshoot, 4.0);
    const std::size_t at = std::size_t(atFraction * double(c.size()));
    for (std::size_t i = 0; i < c.size(); ++i) {
      p.push_back(c[i]);
      if (i == at) {
        for (int k = 0; k <= 16; ++k) p.push_back(c[i] + 8 * Vec2(std::cos(2 * M_PI * (k + 0.5) / 16), std::sin(2 * M_PI * (k + 0.5) / 16)));
        p.push_back(c[i]);
      }
    }
    return std::make_pair(p, c[at]);
  };
  const auto [knotted, knotAt] = withKnot(-5, 0.25);
  const ClosedLoop k = closeLoop(Stroke(knotted));
  ASSERT_TRUE(k.crossing.has_value());
  EXPECT_LT((*k.crossing - knotAt).norm(), 16.0);
  // With an overshoot as well: the overshoot goes, and the knot is what is named.
  const auto [both, knotAt2] = withKnot(40, 0.5);
  const ClosedLoop b = closeLoop(Stroke(both));
  ASSERT_TRUE(b.crossing.has_value());
  EXPECT_LT((*b.crossing - knotAt2).norm(), 16.0);
  // A figure eight with a small second lobe (radius 30 px beside 100, crossing the big loop
  // near its start and back) is no overshoot.
  std::vector<Vec2> lobes;
  for (int i = 0; i <= 120; ++i) {
    const double a = 2 * M_PI * i / 120;
    lobes.emplace_back(200 - 100 * std::cos(a), 200 + 100 * std::sin(a));  // from (100, 200) round
  }
  for (int i = 0; i <= 40; ++i) {
    const double a = 2 * M_PI * i / 40;
    lobes.emplace_back(75 + 30 * std::cos(a), 200 - 30 * std::sin(a));  // from (105, 200) out and back in
  }
  lobes.emplace_back(112, 204);
  EXPECT_TRUE(closeLoop(Stroke(lobes)).crossing.has_value());
}

TEST(CloseLoop, TheCrossingIsNamedInTheError) {
  try {
    requireNoSelfCrossing(Stroke(fixtures::figureEight(80), true), "contour 1");
    FAIL() << "a figure eight crosses itself";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidStroke);
    EXPECT_NE(std::string(e.what()).find("contour 1 crosses itself at pixel (200, 200)"), std::string::npos) << e.what();
    ASSERT_TRUE(e.pixel().has_value());
    EXPECT_NEAR((*e.pixel())[0], 200, 3);
    EXPECT_NEAR((*e.pixel())[1], 200, 3);
  }
  EXPECT_NO_THROW(requireNoSelfCrossing(Stroke(fixtures::handDrawnCircle(100, -10)), "contour 1"));
}
