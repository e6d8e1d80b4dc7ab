#pragma once
/// Strokes on the screen to copy-paste data (copy-paste paper, section 3.2): the stroke over the
/// repeated part to a span along the source's axis, and the two handle strokes to 3D handles:
/// the first projected onto the ground (the horizontal plane at `groundHeight` along `up`), the
/// second, drawn up from one of its ends, onto the vertical plane through that end facing the
/// camera (the SKETCH system's convention the paper follows).

#include <utility>

#include "cutaway/geometry/camera.h"
#include "cutaway/geometry/stroke.h"
#include "cutaway/repeat/paste.h"
#include "cutaway/repeat/source.h"

namespace cutaway::repeat {

/// The span along the aligned source's axis (world units of the aligned frame: its x for
/// Axis::X, y for Axis::Y) that the stroke's two ends point at: for each end, where the ray
/// through that pixel crosses the source's own plane (its two largest axes, through its
/// centroid), or, seen nearly edge-on, the point of the axis line nearest the ray. Returns (from, to)
/// ascending. Throws Error(InvalidStroke) for a stroke with fewer than 2 points or NaN, and
/// Error(InvalidArgument) when a ray runs along the axis.
std::pair<double, double> strokeAxisSpan(const Alignment& alignment, Axis axis, const geometry::Camera& camera, const geometry::Stroke& stroke);

/// The handles drawn as two strokes in `camera`: `path` projected onto the ground plane (each
/// pixel's ray met with it; pixels whose rays miss it, looking up or along it, are dropped),
/// `vertical` measured on the vertical plane through the path's end nearer its first point:
/// the handle goes from that end straight up by the stroke's rise on that plane. Throws
/// Error(InvalidStroke) naming the stroke when fewer than 2 of its points land, and
/// Error(InvalidArgument) when the vertical stroke does not rise.
Handles handlesFromStrokes(const geometry::Camera& camera, const geometry::Stroke& path, const geometry::Stroke& vertical, double groundHeight,
                           const Vec3& up = Vec3::UnitY());

}  // namespace cutaway::repeat
