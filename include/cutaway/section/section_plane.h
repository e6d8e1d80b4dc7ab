#pragma once
/// The cross-section plane of the section module (owada2008 section 4): the plane through a
/// straight screen stroke, perpendicular to the screen; strokes on it; the view facing it.

#include <vector>

#include "cutaway/geometry/camera.h"
#include "cutaway/geometry/mesh.h"
#include "cutaway/geometry/plane.h"
#include "cutaway/geometry/stroke.h"

namespace cutaway::section {

using geometry::Plane;
using geometry::PlaneFrame;

/// How straight a split stroke must be: no point farther than this fraction of the distance
/// between its ends from the line through them (a hesitant hand wobbles a few percent).
inline constexpr double kStraightTolerance = 0.12;

/// The plane through the straight stroke `stroke` (first to last point) drawn through
/// `camera`, containing the view rays through its ends (perpendicular to the screen). Its
/// normal points to the stroke's `side` (+1 left, -1 right, as the user sees the screen): the
/// side a split deactivates. Throws Error(InvalidStroke) for fewer than 2 points, NaN, ends
/// closer than 4 pixels, or a stroke that is not straight (kStraightTolerance).
Plane splitPlane(const geometry::Camera& camera, const geometry::Stroke& stroke, int side = 1);

/// The stroke's end points as a two-point stroke (the line a split deactivates along).
geometry::Stroke splitLine(const geometry::Stroke& stroke);

/// The points where the view rays through the stroke's points meet `plane` (world units).
/// Throws Error(InvalidStroke) naming the first point whose ray misses the plane (parallel to
/// it, or meeting it behind the eye).
std::vector<Vec3> strokeOnPlane(const geometry::Camera& camera, const geometry::Stroke& stroke, const Plane& plane);

/// The camera after a split: looking straight at the section from the removed side, at the
/// point of the plane nearest `camera`'s target, as far from it as `camera` was, with `camera`'s
/// up kept where it is not along the view direction.
geometry::Camera sectionCamera(const geometry::Camera& camera, const Plane& plane);

/// The frame the section module draws in: planeFrame(plane) (geometry/plane.h); a plane's 2D
/// coordinates in Documents (`plane_points`) are in this frame.
PlaneFrame sectionFrame(const Plane& plane);

}  // namespace cutaway::section
