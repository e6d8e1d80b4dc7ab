#pragma once
/// A freehand stroke: a 2D polyline in screen pixels (x right, y down), as the mouse drew it.

#include <optional>
#include <string>
#include <vector>

#include "cutaway/geometry/types.h"

namespace cutaway::geometry {

class Camera;

/// A corner found near the end of a stroke (owada2003 section 3.3: a cut stroke that ends with
/// a corner deactivates instead of cutting; the corner's direction picks the side).
struct EndCorner {
  std::size_t index = 0;  ///< index of the corner point in the stroke
  double angleDeg = 0;    ///< turning angle at the corner, degrees in (0, 180]
  Vec2 tail;              ///< unit direction of the short tail after the corner
  int side = 0;           ///< +1 if the tail turns left (counter-clockwise on screen), -1 right
};

struct StrokeOptions {
  /// A stroke is closed when its ends are within this many pixels, or within
  /// closeFraction * length, whichever is larger.
  double closeDistancePx = 12.0;
  double closeFraction = 0.1;
  /// A turning angle above this (degrees) within the last tailFraction of the stroke is a corner.
  double cornerAngleDeg = 60.0;
  double tailFraction = 0.25;
};

class Stroke {
 public:
  Stroke() = default;
  explicit Stroke(std::vector<Vec2> points, bool closed = false);

  const std::vector<Vec2>& points() const { return mPoints; }
  std::size_t size() const { return mPoints.size(); }
  bool empty() const { return mPoints.empty(); }
  /// Whether the last point connects back to the first.
  bool closed() const { return mClosed; }
  void setClosed(bool closed) { mClosed = closed; }

  /// Total length in pixels (including the closing segment when closed).
  double length() const;
  /// Signed area in pixels^2 of the closed polygon; positive when counter-clockwise in a
  /// y-up frame (that is, clockwise as seen on a y-down screen).
  double signedArea() const;
  /// Unit vector from the first to the last point, or from the first point along the stroke
  /// when the stroke is closed; zero for strokes shorter than a pixel.
  Vec2 direction() const;

  /// Throws Error(InvalidStroke) naming the problem: fewer than `minPoints` points, NaN or
  /// infinite coordinates, or zero length.
  void validate(std::size_t minPoints = 2) const;

  /// New stroke with points spaced `spacing` pixels apart along the arc (spacing > 0). Throws
  /// Error(InvalidArgument) for a bad spacing, Error(InvalidStroke) when that would take more
  /// than a million points (a stroke of non-finite or astronomical length).
  Stroke resampled(double spacing) const;
  /// New stroke with `iterations` passes of a [1/4, 1/2, 1/4] filter; ends stay fixed when open.
  Stroke smoothed(int iterations = 1) const;
  /// Whether the ends are close enough to treat the stroke as closed (see StrokeOptions).
  bool looksClosed(const StrokeOptions& options = {}) const;
  /// Whether any two non-adjacent segments cross or touch (O(n^2) robust orientation tests:
  /// about 10 ms for 2000 points).
  bool selfIntersects() const { return selfCrossing().has_value(); }
  /// A point where two non-adjacent segments cross or touch (the first pair in stroke order),
  /// or nullopt when none do.
  std::optional<Vec2> selfCrossing() const;
  /// The sharpest corner in the last part of the stroke, if its turning angle exceeds the
  /// threshold.
  std::optional<EndCorner> endCorner(const StrokeOptions& options = {}) const;

 private:
  std::vector<Vec2> mPoints;
  bool mClosed = false;
};

/// How much of a hand-drawn closed stroke closeLoop may take as overshoot.
struct LoopOptions {
  /// The part trimmed off (before the loop's start and past its end together) is at most this
  /// fraction of the stroke's length.
  double maxTrimFraction = 0.3;
  /// ...and encloses at most this fraction of the loop's area, without crossing itself: a
  /// figure eight's second lobe is no overshoot.
  double maxTrimAreaFraction = 0.03;
  /// A hesitation (the hand backing up at an end and going on: a small loop there) is cut off
  /// when it is at most this fraction of the stroke's length and lies within twice that of the
  /// stroke's first or last point; a knot further in is a real crossing.
  double maxHesitationFraction = 0.06;
  /// Ends that run back over each other without crossing are joined where they come within
  /// this fraction of the stroke's length.
  double overlapFraction = 0.05;
};

/// A closed stroke as closeLoop reads it.
struct ClosedLoop {
  Stroke loop;                   ///< closed; the drawn stroke itself unless trimmed
  bool trimmed = false;          ///< an overshoot past the start (or a hesitation at an end) was cut off
  std::optional<Vec2> crossing;  ///< where the loop still crosses itself, in pixels; set only
                                 ///< when it does (the loop is then no contour)
};

/// The loop a hand means by a closed stroke (owada2003's contours, the section's dividing
/// loops). Repeated points in a row are dropped. A stroke that does not cross itself as a
/// closed polygon is kept as it is (a gap between its ends closes with a straight segment).
/// One that does is trimmed where its tail crosses its head (or runs back over it,
/// LoopOptions::overlapFraction), and where a hesitation at an end crosses itself, when what
/// is cut off is small (LoopOptions) and what is left crosses nothing; of several such places,
/// the one that cuts off least first. Otherwise `crossing` names where what is left crosses
/// itself. About n^2 robust orientation tests for n points, a few times over (a 2000-point
/// stroke: tens of milliseconds). Does not throw; validate the stroke first.
ClosedLoop closeLoop(const Stroke& drawn, const LoopOptions& options = {});

/// Throws Error(InvalidStroke) "<what> crosses itself at pixel (x, y)" with the pixel attached
/// (Error::pixel) when `stroke` crosses or touches itself.
void requireNoSelfCrossing(const Stroke& stroke, const std::string& what);
/// As above for a crossing already found at `at`.
[[noreturn]] void throwSelfCrossing(const std::string& what, const Vec2& at);

/// The open stroke with a point added before its first and after its last, far past the
/// camera's viewport (4 (width + height) pixels beyond them), outward along the line from the
/// first point at least 8 pixels from that end (or from the other end) to the end: the line a
/// ScreenMask (a sketch cut, a deactivation, a split) divides the screen by; see leftDistance
/// in planar.h. Throws as stroke.validate(2).
Stroke extendToScreenEdges(const Stroke& stroke, const Camera& camera);

}  // namespace cutaway::geometry
