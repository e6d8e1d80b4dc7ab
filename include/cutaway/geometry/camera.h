#pragma once
/// A camera: where the eye is, where it looks, and how it maps the world to screen pixels.
/// Pixels have their origin at the top-left corner of the viewport, x right, y down; pixel
/// (i, j) covers [i, i+1) x [j, j+1), so its center is (i + 0.5, j + 0.5).

#include <nlohmann/json_fwd.hpp>

#include "cutaway/geometry/types.h"

namespace cutaway::geometry {

enum class Projection { Orthographic, Perspective };

/// A ray in world space; `direction` has unit length.
struct Ray {
  Vec3 origin;
  Vec3 direction;
};

class Camera {
 public:
  Projection projection = Projection::Perspective;
  Vec3 eye{0, 0, 5};      ///< world position of the eye
  Vec3 target{0, 0, 0};   ///< world point at the center of the view
  Vec3 up{0, 1, 0};       ///< world direction that appears upward (need not be orthogonal)
  double fovYDeg = 35.0;  ///< perspective: vertical field of view, degrees in (0, 180)
  double orthoHeight = 2.0;  ///< orthographic: world height of the view, > 0
  double zNear = 0.01;    ///< near plane distance from the eye, > 0
  double zFar = 100.0;    ///< far plane distance, > zNear
  int width = 800;        ///< viewport width in pixels, >= 1
  int height = 600;       ///< viewport height in pixels, >= 1

  /// Throws Error(InvalidArgument) naming the first field that is NaN or out of range.
  void validate() const;

  /// World-to-camera matrix (camera looks down -z, y up).
  Mat4 viewMatrix() const;
  /// Camera-to-clip matrix (OpenGL conventions, depth in [-1, 1]).
  Mat4 projectionMatrix() const;

  /// Screen pixel coordinates (x, y) and normalized depth in [0, 1] of a world point.
  Vec3 project(const Vec3& world) const;
  /// World point at screen pixel (x, y) and normalized depth in [0, 1]; inverse of project().
  Vec3 unproject(const Vec3& screen) const;
  /// The ray from the eye (or, orthographic, from the near plane) through pixel position (x, y).
  Ray ray(double x, double y) const;
  /// Unit vector from the eye to the target.
  Vec3 forward() const;

  /// A camera that shows the axis-aligned box [lo, hi] whole, looking from `yawDeg` around the
  /// y axis (0 = from +z) and `pitchDeg` above the horizon.
  static Camera framing(const Vec3& lo, const Vec3& hi, double yawDeg, double pitchDeg, int width,
                        int height, Projection projection = Projection::Perspective);

  bool operator==(const Camera&) const = default;
};

/// A camera's world-to-pixel map with its 4 x 4 matrices computed once (Camera::project() and
/// unproject() build them on every call), for loops over many points: the same results bit
/// for bit. Allocates nothing once built.
class CameraProjector {
 public:
  /// Throws as Camera::validate() (which it calls only when the camera looks invalid, so that
  /// building one for a valid camera allocates nothing).
  explicit CameraProjector(const Camera& camera);
  /// As Camera::project(); `clipW`, when given, receives the clip w (> 0 in front of the eye).
  Vec3 project(const Vec3& world, double* clipW = nullptr) const;
  /// As Camera::unproject().
  Vec3 unproject(const Vec3& screen) const;

 private:
  Mat4 mForward, mInverse;
  double mWidth = 1, mHeight = 1;
};

/// Writes every field (the Document format's camera object).
void to_json(nlohmann::json& j, const Camera& camera);
/// Reads a camera; throws Error(FileFormat) naming the missing or invalid field.
void from_json(const nlohmann::json& j, Camera& camera);

}  // namespace cutaway::geometry
