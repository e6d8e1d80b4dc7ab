#include "cutaway/sketch/inflate.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cutaway/error.h"
#include "fixtures/sketch_fixtures.h"

using namespace cutaway;
using namespace cutaway::sketch;
using geometry::Stroke;

TEST(Inflate, CircleBecomesAHemisphere) {
  HeightField h = inflate({fixtures::circleStroke(100, 200, 200, false, 120)});
  EXPECT_NEAR(h.at(Vec2(200, 200)), 100.0, 3.0);
  EXPECT_NEAR(h.at(Vec2(260, 200)), std::sqrt(100.0 * 100 - 60.0 * 60), 3.0);
  EXPECT_NEAR(h.maxHeight(), 100.0, 3.0);
  EXPECT_EQ(h.at(Vec2(320, 200)), 0.0);
  EXPECT_LT(h.distance(Vec2(200, 200)), 0.0);
  EXPECT_NEAR(h.distance(Vec2(305, 200)), 5.0, 1.0);
}

TEST(Inflate, NestedContoursLeaveAHole) {
  HeightField h = inflate({fixtures::circleStroke(100, 200, 200, false, 120), fixtures::circleStroke(40, 200, 200, true, 80)});
  EXPECT_EQ(h.at(Vec2(200, 200)), 0.0);
  EXPECT_GT(h.at(Vec2(270, 200)), 20.0);
  EXPECT_GT(h.distance(Vec2(200, 200)), 0.0);
}

TEST(Inflate, ThinPartsStayThin) {
  // A long bar 20 px wide: the height stays near the bar's half width, not the length.
  Stroke bar({{0, 0}, {400, 0}, {400, 20}, {0, 20}}, true);
  HeightField h = inflate({bar});
  EXPECT_LT(h.at(Vec2(200, 10)), 20.0);
  EXPECT_GT(h.at(Vec2(200, 10)), 8.0);
}

TEST(Inflate, BadStrokesAreRejected) {
  auto expectStrokeError = [](const std::vector<Stroke>& s, const std::string& needle) {
    try {
      inflate(s);
      FAIL() << needle;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidStroke) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectStrokeError({}, "at least one");
  expectStrokeError({Stroke()}, "contour 1");
  expectStrokeError({Stroke({{5, 5}})}, "contour 1");
  expectStrokeError({Stroke({{0, 0}, {10, 0}, {std::nan(""), 10}}, true)}, "not a finite");
  expectStrokeError({Stroke({{0, 0}, {100, 100}, {100, 0}, {0, 100}}, true)}, "crosses itself");
  expectStrokeError({fixtures::circleStroke(50, 100, 100, false, 120), fixtures::circleStroke(50, 140, 100, false, 120)}, "cross each other");
  expectStrokeError({Stroke({{0, 0}, {100, 0}, {200, 0}}, true)}, "contour 1");  // folds back on itself
}
