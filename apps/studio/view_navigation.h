#pragma once
/// Mouse navigation of the 3D view (orbit, pan, zoom, frame) and the eased camera animation of
/// owada2003 section 3.5. Pure functions on geometry::Camera, so they are tested without a window.

#include "cutaway/geometry/camera.h"

namespace cutaway::studio {

/// How dragging turns the view.
enum class OrbitMode {
  Turntable,  ///< about the world's up axis (+y) and the view's right axis: never rolls, stops 1 degree short of the poles
  Trackball,  ///< about the view's own up and right axes (the view may roll)
};

/// Turns the eye around the target: `dxPx` across, `dyPx` up and down, 0.4 degrees per pixel,
/// as `mode` says. Keeps the distance to the target. A turntable orbit also levels a view that
/// was rolled (its up becomes world +y made perpendicular to the view).
void orbit(geometry::Camera& camera, double dxPx, double dyPx, OrbitMode mode = OrbitMode::Turntable);

/// The standard views, with world +y up the screen (top and bottom: -z and +z up).
enum class ViewPreset { Front, Back, Left, Right, Top, Bottom, Iso };
/// The direction from the target to the eye of a preset: front +z, back -z, right +x, left -x,
/// top +y, bottom -y, iso (1, 1, 1) normalized (front, right and top at once).
Vec3 presetDirection(ViewPreset preset);
/// Turns the camera to the preset, keeping its target and distance, then frames the box
/// [lo, hi] unless it is empty (lo > hi).
void viewPreset(geometry::Camera& camera, ViewPreset preset, const Vec3& lo, const Vec3& hi);
/// Moves eye and target together so the point under the cursor follows it (pixels).
void pan(geometry::Camera& camera, double dxPx, double dyPx);
/// Moves the eye toward the target by 12% per step (negative steps move away); orthographic
/// cameras scale their height instead. Distance stays in [1e-4, 1e5].
void zoom(geometry::Camera& camera, double steps);
/// Keeps the viewing direction and fits the box [lo, hi] in the view.
void frameBox(geometry::Camera& camera, const Vec3& lo, const Vec3& hi);

/// The camera part of the way from `a` to `b`: target and distance interpolated, the view
/// orientation by spherical interpolation; t in [0, 1] (0 gives a, 1 gives b exactly).
geometry::Camera interpolateCamera(const geometry::Camera& a, const geometry::Camera& b, double t);
/// Ease-in-out (smoothstep of the cubic kind): 0 -> 0, 1 -> 1, zero slope at both ends.
double easeInOut(double t);

/// An animation between two cameras over `seconds` (owada2003's automatic rotation, ~0.5 s).
class CameraAnimation {
 public:
  void start(const geometry::Camera& from, const geometry::Camera& to, double now, double seconds = 0.5);
  bool active() const { return mActive; }
  /// The camera at time `now` (seconds, same clock as start); finishes exactly at `to`.
  geometry::Camera at(double now);
  const geometry::Camera& destination() const { return mTo; }
  void stop() { mActive = false; }

 private:
  geometry::Camera mFrom, mTo;
  double mStart = 0, mSeconds = 0.5;
  bool mActive = false;
};

}  // namespace cutaway::studio
