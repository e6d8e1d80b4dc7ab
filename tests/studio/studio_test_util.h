#pragma once
// Drives a StudioApp the way the window does: mouse presses, moves and releases in view pixels.

#include <cmath>
#include <vector>

#include "studio_app.h"

namespace cutaway::fixtures {

inline void drawStroke(studio::StudioApp& app, const std::vector<Vec2>& points) {
  app.mouseDown(studio::MouseButton::Left, points.front().x(), points.front().y());
  for (std::size_t i = 1; i < points.size(); ++i) app.mouseMove(points[i].x(), points[i].y());
  app.mouseUp(studio::MouseButton::Left, points.back().x(), points.back().y());
}

/// A circle of `n` points starting and ending at angle 0, as a hand (or xdotool) draws it.
inline std::vector<Vec2> circlePoints(double cx, double cy, double r, int n = 40) {
  std::vector<Vec2> p;
  for (int i = 0; i <= n; ++i) p.emplace_back(cx + r * std::cos(2 * M_PI * i / n), cy - r * std::sin(2 * M_PI * i / n));
  return p;
}

inline std::vector<Vec2> linePoints(Vec2 a, Vec2 b, int n = 30) {
  std::vector<Vec2> p;
  for (int i = 0; i <= n; ++i) p.push_back(a + (b - a) * (double(i) / n));
  return p;
}

}  // namespace cutaway::fixtures
