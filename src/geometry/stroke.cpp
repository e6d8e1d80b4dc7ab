#include "cutaway/geometry/stroke.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "cutaway/error.h"
#include "cutaway/geometry/camera.h"

namespace cutaway::geometry {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

CGAL::Orientation orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return CGAL::orientation(Kernel::Point_2(a.x(), a.y()), Kernel::Point_2(b.x(), b.y()),
                           Kernel::Point_2(c.x(), c.y()));
}

bool onSegment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

bool segmentsIntersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4 && o1 != CGAL::COLLINEAR && o2 != CGAL::COLLINEAR &&
      o3 != CGAL::COLLINEAR && o4 != CGAL::COLLINEAR)
    return true;
  if (o1 == CGAL::COLLINEAR && onSegment(a, b, c)) return true;
  if (o2 == CGAL::COLLINEAR && onSegment(a, b, d)) return true;
  if (o3 == CGAL::COLLINEAR && onSegment(c, d, a)) return true;
  if (o4 == CGAL::COLLINEAR && onSegment(c, d, b)) return true;
  return false;
}

// Where segments a-b and c-d cross (strictly inside both), or nullopt.
std::optional<Vec2> segmentCrossing(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto cross = [](const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); };
  const Vec2 r = b - a, q = d - c;
  const double den = cross(r, q);
  if (den == 0) return std::nullopt;
  const double t = cross(c - a, q) / den, u = cross(c - a, r) / den;
  if (!(t > 0 && t < 1 && u > 0 && u < 1)) return std::nullopt;  // NaN too
  return Vec2(a + t * r);
}

// A point where segments a-b and c-d cross or touch (collinear overlaps included), or nullopt.
std::optional<Vec2> touchingPoint(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (!segmentsIntersect(a, b, c, d)) return std::nullopt;
  if (const auto x = segmentCrossing(a, b, c, d)) return x;
  for (const Vec2* p : {&c, &d})
    if (orient(a, b, *p) == CGAL::COLLINEAR && onSegment(a, b, *p)) return *p;
  return orient(c, d, a) == CGAL::COLLINEAR && onSegment(c, d, a) ? a : b;
}

// Arc length from the first point to each point of an open polyline.
std::vector<double> arcLengths(const std::vector<Vec2>& p) {
  std::vector<double> arc(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i) arc[i] = arc[i - 1] + (p[i] - p[i - 1]).norm();
  return arc;
}

double polygonArea(const std::vector<Vec2>& p) { return Stroke(p, true).signedArea(); }

// One way to trim a drawn stroke, found at the crossing x of segments i and j (or, for an
// overlap, the head point i and the tail point j): kept later as a polygon only if it wins.
struct TrimCandidate {
  enum class Kind { KeepLoop, DropLoop, Overlap } kind = Kind::KeepLoop;
  std::size_t i = 0, j = 0;
  Vec2 x = Vec2::Zero();
  double trimmed = 0;  // length cut off, pixels
};

std::vector<Vec2> pointRange(const std::vector<Vec2>& p, std::size_t from, std::size_t to) {
  return std::vector<Vec2>(p.begin() + std::ptrdiff_t(from), p.begin() + std::ptrdiff_t(to));
}

// The kept stroke and the cut-off polygon of a candidate. A crossing splits the stroke into A
// (up to x), B (the loop from x back to x) and C (after x).
std::pair<std::vector<Vec2>, std::vector<Vec2>> trimParts(const std::vector<Vec2>& p, const TrimCandidate& t) {
  const std::size_t n = p.size();
  std::vector<Vec2> loopB{t.x}, aXc = pointRange(p, 0, t.i + 1);
  if (t.kind == TrimCandidate::Kind::Overlap) {
    std::vector<Vec2> cut = aXc;
    const std::vector<Vec2> after = pointRange(p, t.j, n);
    cut.insert(cut.end(), after.begin(), after.end());
    return {pointRange(p, t.i, t.j), cut};
  }
  const std::vector<Vec2> inner = pointRange(p, t.i + 1, t.j + 1), after = pointRange(p, t.j + 1, n);
  loopB.insert(loopB.end(), inner.begin(), inner.end());
  aXc.push_back(t.x);
  aXc.insert(aXc.end(), after.begin(), after.end());
  return t.kind == TrimCandidate::Kind::KeepLoop ? std::make_pair(loopB, aXc) : std::make_pair(aXc, loopB);
}

// Trims where the stroke crosses itself near its ends: an overshoot keeps B, cutting off A and
// C together at most `budget` pixels of stroke; a hesitation at an end (the hand backed up and
// went on: a short B within `hesitation` pixels of the first or last point) keeps A, x, C.
std::vector<TrimCandidate> crossingTrims(const std::vector<Vec2>& p, const std::vector<double>& arc, double budget, double hesitation) {
  std::vector<TrimCandidate> out;
  const std::size_t n = p.size();
  const double total = arc.back();
  const double reach = std::max(budget, 2 * hesitation);
  for (std::size_t i = 0; i + 3 < n; ++i) {
    if (arc[i] > reach && total - arc[i + 1] > reach) continue;  // x must lie near an end
    for (std::size_t j = i + 2; j + 1 < n; ++j) {
      const auto x = segmentCrossing(p[i], p[i + 1], p[j], p[j + 1]);
      if (!x) continue;
      const double lenA = arc[i] + (*x - p[i]).norm(), lenC = (p[j + 1] - *x).norm() + total - arc[j + 1];
      const double lenB = total - lenA - lenC;
      if (lenA + lenC <= budget) out.push_back({TrimCandidate::Kind::KeepLoop, i, j, *x, lenA + lenC});
      if (lenB <= hesitation && (lenB + lenC <= 2 * hesitation || lenA + lenB <= 2 * hesitation))
        out.push_back({TrimCandidate::Kind::DropLoop, i, j, *x, lenB});
    }
  }
  return out;
}

// The tail running back over the head without crossing it (touching, or collinear): the loop
// from a head point to the nearest tail point within `gap` pixels, that tail point dropped as
// the head's twin.
std::optional<TrimCandidate> overlapTrim(const std::vector<Vec2>& p, const std::vector<double>& arc, double budget, double gap) {
  const std::size_t n = p.size();
  const double total = arc.back();
  std::size_t bi = 0, bj = 0;
  double best = gap * gap;
  for (std::size_t i = 0; i < n && arc[i] <= budget; ++i)
    for (std::size_t j = n - 1; j > i + 2 && total - arc[j] + arc[i] <= budget; --j)
      if ((p[j] - p[i]).squaredNorm() < best) best = (p[j] - p[i]).squaredNorm(), bi = i, bj = j;
  if (bj == 0) return std::nullopt;
  return TrimCandidate{TrimCandidate::Kind::Overlap, bi, bj, p[bi], arc[bi] + total - arc[bj]};
}

// The least trim whose cut-off part is small beside what it keeps and crosses nothing itself
// (so its area is what it covers), as the kept stroke; nullopt when there is none.
std::optional<std::vector<Vec2>> smallestTrim(const std::vector<Vec2>& p, double budget, const LoopOptions& options) {
  const std::vector<double> arc = arcLengths(p);
  const double hesitation = std::min(budget, options.maxHesitationFraction * arc.back());
  std::vector<TrimCandidate> candidates = crossingTrims(p, arc, budget, hesitation);
  if (auto t = overlapTrim(p, arc, budget, options.overlapFraction * arc.back())) candidates.push_back(*t);
  std::sort(candidates.begin(), candidates.end(), [](const TrimCandidate& a, const TrimCandidate& b) { return a.trimmed < b.trimmed; });
  // Each test builds two polygons and checks one for crossings; a hand's trim is among the first.
  if (candidates.size() > 16) candidates.resize(16);
  for (const auto& t : candidates) {
    auto [kept, cutOff] = trimParts(p, t);
    const double area = std::abs(polygonArea(kept));
    if (kept.size() < 3 || !(area > 0) || std::abs(polygonArea(cutOff)) > options.maxTrimAreaFraction * area) continue;
    if (cutOff.size() > 3 && Stroke(cutOff, true).selfIntersects() && t.kind != TrimCandidate::Kind::Overlap) continue;
    return std::move(kept);
  }
  return std::nullopt;
}

// The points without repeats in a row (a repeated point makes its neighbours' segments touch).
std::vector<Vec2> withoutRepeats(const std::vector<Vec2>& p) {
  std::vector<Vec2> out;
  for (const Vec2& q : p)
    if (out.empty() || q != out.back()) out.push_back(q);
  while (out.size() > 1 && out.back() == out.front()) out.pop_back();
  return out;
}

}  // namespace

ClosedLoop closeLoop(const Stroke& drawn, const LoopOptions& options) {
  ClosedLoop out;
  out.loop = Stroke(withoutRepeats(drawn.points()), true);
  out.crossing = out.loop.selfCrossing();
  if (!out.crossing || out.loop.size() < 4) return out;
  // Trim the least that removes a crossing near the ends, again while the loop still crosses
  // itself (a hesitation, then an overshoot), within one budget for the whole stroke.
  std::vector<Vec2> p = out.loop.points();
  double length = Stroke(p).length();
  double budget = options.maxTrimFraction * length;
  for (int round = 0; round < 4 && budget > 0; ++round) {
    std::optional<std::vector<Vec2>> kept = smallestTrim(p, budget, options);
    if (!kept) break;
    const double keptLength = Stroke(*kept).length();
    budget -= length - keptLength;
    length = keptLength;
    p = std::move(*kept);
    if (const auto x = Stroke(p, true).selfCrossing()) {
      out.crossing = x;  // what is left crosses here: the place to show if nothing more can go
      continue;
    }
    out.loop = Stroke(std::move(p), true);
    out.trimmed = true;
    out.crossing.reset();
    return out;
  }
  return out;  // the stroke as drawn (repeats dropped), with the crossing left
}

Stroke::Stroke(std::vector<Vec2> points, bool closed) : mPoints(std::move(points)), mClosed(closed) {}

double Stroke::length() const {
  double len = 0;
  for (std::size_t i = 1; i < mPoints.size(); ++i) len += (mPoints[i] - mPoints[i - 1]).norm();
  if (mClosed && mPoints.size() > 2) len += (mPoints.front() - mPoints.back()).norm();
  return len;
}

double Stroke::signedArea() const {
  double a = 0;
  for (std::size_t i = 0, n = mPoints.size(); i < n; ++i) {
    const Vec2& p = mPoints[i];
    const Vec2& q = mPoints[(i + 1) % n];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

Vec2 Stroke::direction() const {
  if (mPoints.size() < 2) return Vec2::Zero();
  Vec2 d = mClosed ? Vec2(mPoints[1] - mPoints[0]) : Vec2(mPoints.back() - mPoints.front());
  double n = d.norm();
  return n < 1e-12 ? Vec2::Zero() : Vec2(d / n);
}

void Stroke::validate(std::size_t minPoints) const {
  if (mPoints.size() < minPoints) {
    throw Error(ErrorCode::InvalidStroke, "stroke has " + std::to_string(mPoints.size()) +
                                              " point(s); at least " + std::to_string(minPoints) +
                                              " are needed");
  }
  for (std::size_t i = 0; i < mPoints.size(); ++i) {
    if (!std::isfinite(mPoints[i].x()) || !std::isfinite(mPoints[i].y())) {
      throw Error(ErrorCode::InvalidStroke,
                  "stroke point " + std::to_string(i) + " is not a finite number");
    }
  }
  if (length() < 1e-9) throw Error(ErrorCode::InvalidStroke, "stroke has zero length");
}

Stroke Stroke::resampled(double spacing) const {
  if (!(spacing > 0) || !std::isfinite(spacing)) {
    throw Error(ErrorCode::InvalidArgument,
                "resample spacing must be a positive number of pixels, got " + std::to_string(spacing));
  }
  if (mPoints.size() < 2) return *this;
  // A stroke millions of pixels long is no hand's (and would make the loop below step by
  // less than its rounding far from the start, never ending).
  constexpr double kMaxPoints = 1e6;
  const double total = length();
  if (!(total / spacing <= kMaxPoints)) {
    char what[160];
    std::snprintf(what, sizeof what, "a stroke %.6g long is too long to resample every %.6g (more than %.0f points)", total, spacing,
                  kMaxPoints);
    throw Error(ErrorCode::InvalidStroke, what);
  }
  std::vector<Vec2> src = mPoints;
  if (mClosed) src.push_back(mPoints.front());
  std::vector<Vec2> out{src.front()};
  double carry = 0;  // arc length since the last emitted point
  for (std::size_t i = 1; i < src.size(); ++i) {
    Vec2 a = src[i - 1], b = src[i];
    double seg = (b - a).norm();
    double t = spacing - carry;
    while (t <= seg) {
      out.push_back(a + (b - a) * (t / seg));
      t += spacing;
    }
    carry = seg - (t - spacing);
  }
  if (mClosed) {
    // Drop a last point that (nearly) repeats the first.
    if (out.size() > 1 && (out.back() - out.front()).norm() < 0.5 * spacing) out.pop_back();
  } else if ((out.back() - src.back()).norm() > 1e-9) {
    if ((out.back() - src.back()).norm() < 0.5 * spacing && out.size() > 1) out.back() = src.back();
    else out.push_back(src.back());
  }
  return Stroke(std::move(out), mClosed);
}

Stroke Stroke::smoothed(int iterations) const {
  std::vector<Vec2> p = mPoints;
  const std::size_t n = p.size();
  if (n < 3) return *this;
  for (int it = 0; it < iterations; ++it) {
    std::vector<Vec2> q = p;
    for (std::size_t i = 0; i < n; ++i) {
      if (!mClosed && (i == 0 || i + 1 == n)) continue;
      const Vec2& prev = p[(i + n - 1) % n];
      const Vec2& next = p[(i + 1) % n];
      q[i] = 0.25 * prev + 0.5 * p[i] + 0.25 * next;
    }
    p.swap(q);
  }
  return Stroke(std::move(p), mClosed);
}

bool Stroke::looksClosed(const StrokeOptions& options) const {
  if (mPoints.size() < 3) return false;
  Stroke open(mPoints, false);
  double gap = (mPoints.front() - mPoints.back()).norm();
  return gap <= std::max(options.closeDistancePx, options.closeFraction * open.length());
}

std::optional<Vec2> Stroke::selfCrossing() const {
  const std::size_t n = mPoints.size();
  const std::size_t segs = mClosed ? n : (n == 0 ? 0 : n - 1);
  for (std::size_t i = 0; i < segs; ++i) {
    const Vec2& a = mPoints[i];
    const Vec2& b = mPoints[(i + 1) % n];
    for (std::size_t j = i + 1; j < segs; ++j) {
      bool adjacent = (j == i + 1) || (mClosed && i == 0 && j + 1 == segs);
      if (adjacent) continue;
      if (const auto x = touchingPoint(a, b, mPoints[j], mPoints[(j + 1) % n])) return x;
    }
  }
  return std::nullopt;
}

std::optional<EndCorner> Stroke::endCorner(const StrokeOptions& options) const {
  const std::size_t n = mPoints.size();
  if (n < 3) return std::nullopt;
  // Measure turning over a window of a few pixels so that jitter does not count as a corner.
  const double total = Stroke(mPoints, false).length();
  const double window = std::max(3.0, 0.03 * total);
  std::vector<double> arc(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) arc[i] = arc[i - 1] + (mPoints[i] - mPoints[i - 1]).norm();
  auto pointAt = [&](double s) {
    s = std::clamp(s, 0.0, total);
    std::size_t i = std::upper_bound(arc.begin(), arc.end(), s) - arc.begin();
    if (i == 0) return mPoints.front();
    if (i >= n) return mPoints.back();
    double seg = arc[i] - arc[i - 1];
    double t = seg > 0 ? (s - arc[i - 1]) / seg : 0;
    return Vec2(mPoints[i - 1] + t * (mPoints[i] - mPoints[i - 1]));
  };
  std::optional<EndCorner> best;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (arc[i] < total * (1.0 - options.tailFraction)) continue;
    if (total - arc[i] < 0.5 * window) continue;  // the tail must have some length
    Vec2 in = mPoints[i] - pointAt(arc[i] - window);
    Vec2 out = pointAt(arc[i] + window) - mPoints[i];
    if (in.norm() < 1e-9 || out.norm() < 1e-9) continue;
    in.normalize();
    out.normalize();
    double cross = in.x() * out.y() - in.y() * out.x();
    double angle = std::atan2(std::abs(cross), in.dot(out)) * 180.0 / M_PI;
    if (angle > options.cornerAngleDeg && (!best || angle > best->angleDeg)) {
      EndCorner c;
      c.index = i;
      c.angleDeg = angle;
      Vec2 tail = mPoints.back() - mPoints[i];
      c.tail = tail.norm() > 1e-9 ? Vec2(tail.normalized()) : out;
      // Screen y points down, so a positive cross product in pixel coordinates is a right turn.
      c.side = cross > 0 ? -1 : 1;
      best = c;
    }
  }
  return best;
}

void throwSelfCrossing(const std::string& what, const Vec2& at) {
  throw Error(ErrorCode::InvalidStroke, what + " crosses itself at " + pixelText({at.x(), at.y()}), {at.x(), at.y()});
}

void requireNoSelfCrossing(const Stroke& stroke, const std::string& what) {
  if (const auto x = stroke.selfCrossing()) throwSelfCrossing(what, *x);
}

Stroke extendToScreenEdges(const Stroke& stroke, const Camera& camera) {
  stroke.validate(2);
  std::vector<Vec2> p = stroke.points();
  const double far = 4.0 * (camera.width + camera.height);
  // End directions over a few pixels, so hand jitter at the very end does not steer them.
  auto direction = [&](bool atEnd) {
    const std::size_t n = p.size();
    const Vec2 from = atEnd ? p[n - 1] : p[0];
    for (std::size_t k = 1; k < n; ++k) {
      const Vec2 q = atEnd ? p[n - 1 - k] : p[k];
      if ((q - from).norm() >= 8.0 || k + 1 == n) return Vec2((from - q).normalized());
    }
    return Vec2(1, 0);
  };
  const Vec2 d0 = direction(false), d1 = direction(true);
  p.insert(p.begin(), p.front() + far * d0);
  p.push_back(p.back() + far * d1);
  return Stroke(std::move(p), false);
}

}  // namespace cutaway::geometry
