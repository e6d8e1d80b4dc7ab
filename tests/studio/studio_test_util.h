#pragma once
// Drives a StudioApp the way the window does: mouse presses, moves and releases in view pixels.

#include <cmath>
#include <vector>

#include "fixtures/sketch_fixtures.h"
#include "studio_app.h"

namespace cutaway::fixtures {

inline void drawStroke(studio::StudioApp& app, const std::vector<Vec2>& points) {
  app.mouseDown(studio::MouseButton::Left, points.front().x(), points.front().y());
  for (std::size_t i = 1; i < points.size(); ++i) app.mouseMove(points[i].x(), points[i].y());
  app.mouseUp(studio::MouseButton::Left, points.back().x(), points.back().y());
}

/// n + 1 evenly spaced points from a to b.
inline std::vector<Vec2> linePoints(Vec2 a, Vec2 b, int n = 30) {
  std::vector<Vec2> p;
  for (int i = 0; i <= n; ++i) p.push_back(a + (b - a) * (double(i) / n));
  return p;
}

}  // namespace cutaway::fixtures
