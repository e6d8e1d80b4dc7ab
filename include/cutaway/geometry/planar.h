#pragma once
/// Small 2D helpers shared by the sketch code and the renderer: the nearest point of a segment,
/// the signed distance to a polyline, and the even-odd inside test of closed polygons by
/// horizontal scanlines. Units are whatever the caller's points use (pixels on the screen,
/// world units in a contour's plane). Nothing here throws or allocates beyond the vector it is
/// handed.

#include <algorithm>
#include <vector>

#include "cutaway/geometry/types.h"

namespace cutaway::geometry {

/// An axis-aligned 2D box; empty until extended.
struct Box2 {
  Vec2 lo{1e300, 1e300};
  Vec2 hi{-1e300, -1e300};
  bool empty() const { return lo.x() > hi.x(); }
  void extend(const Vec2& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
};

/// The point of a segment nearest to a query point.
struct SegmentNearest {
  double t = 0;         ///< its parameter along a -> b, in [0, 1] (0 for a segment of zero length)
  double distance = 0;  ///< its distance to the query point, >= 0
};

/// The point of segment a-b nearest to p: t = clamp((p - a).(b - a) / max(|b - a|^2, 1e-300),
/// 0, 1), so a zero-length segment counts as the point a. NaN coordinates give NaN.
inline SegmentNearest nearestOnSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
  return {t, (p - (a + t * ab)).norm()};
}

/// Signed distance from p to the open polyline `line` (segments of zero length skipped): the
/// distance to its nearest point, positive where p lies on the line's left as seen on a y-down
/// screen (cross(b - a, p - a) < 0 for the nearest segment a-b), negative on its right and on
/// the line itself. Where the nearest point is a vertex, the mean direction of the segments
/// meeting there (an end's own segment at an end) decides the side. 1e300 when every segment
/// has zero length. A ScreenMask's part is where side * leftDistance(the end-extended stroke
/// (extendToScreenEdges in stroke.h), the point projected through its camera) > 0.
inline double leftDistance(const std::vector<Vec2>& line, const Vec2& p) {
  auto cross = [](const Vec2& u, const Vec2& w) { return u.x() * w.y() - u.y() * w.x(); };
  double best = 1e300;
  double sign = 1;
  for (std::size_t k = 0; k + 1 < line.size(); ++k) {
    const Vec2 a = line[k], b = line[k + 1], ab = b - a;
    if (ab.squaredNorm() <= 0) continue;
    const SegmentNearest n = nearestOnSegment(p, a, b);
    if (n.distance >= best) continue;
    best = n.distance;
    if (n.t > 0 && n.t < 1) {
      sign = cross(ab, p - a) < 0 ? 1.0 : -1.0;  // screen y points down: negative cross is left
    } else {
      const std::size_t v = n.t <= 0 ? k : k + 1;
      Vec2 tangent = ab.normalized();
      if (v > 0 && v + 1 < line.size()) {
        const Vec2 in = line[v] - line[v - 1], out = line[v + 1] - line[v];
        if (in.norm() > 0 && out.norm() > 0) tangent = in.normalized() + out.normalized();
      }
      sign = cross(tangent, p - line[v]) < 0 ? 1.0 : -1.0;
    }
  }
  return sign * best;
}

/// Appends to `xs`, in edge order, the x of every point where the horizontal line at height y
/// crosses an edge of the closed polygon `loop` (the last point joins the first). An edge a-b
/// counts when exactly one of a.y, b.y is <= y: a boundary crossing the line at a vertex counts
/// once, one only touching it there 0 or 2 times, a horizontal edge never. The crossing is at
/// a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y). Crossings of several loops appended to one
/// vector describe their even-odd region (see insideEvenOdd).
inline void appendCrossings(const std::vector<Vec2>& loop, double y, std::vector<double>& xs) {
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vec2 &a = loop[i], &b = loop[(i + 1) % loop.size()];
    if ((a.y() <= y) != (b.y() <= y)) xs.push_back(a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
  }
}

/// Even-odd inside test on one scanline: whether the point at `x` of the line whose crossings
/// (from appendCrossings, for every loop, in any order) are `xs` lies inside, that is whether
/// an odd number of them lie strictly to its right. Points inside an odd number of loops are
/// inside, so nested loops make holes.
inline bool insideEvenOdd(const std::vector<double>& xs, double x) {
  bool inside = false;
  for (const double c : xs)
    if (x < c) inside = !inside;
  return inside;
}

}  // namespace cutaway::geometry
