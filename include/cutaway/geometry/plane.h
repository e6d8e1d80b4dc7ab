#pragma once
/// Oriented planes and their 2D frames (cut planes, cross-sections).

#include "cutaway/geometry/types.h"

namespace cutaway::geometry {

/// The half-space boundary n . x + d = 0; points with n . x + d > 0 are cut away.
struct Plane {
  Vec3 normal{0, 0, 1};  ///< need not be unit length, must be finite and non-zero
  double offset = 0;     ///< d

  /// Signed distance to the plane in world units (normal normalized).
  double distance(const Vec3& p) const { return (normal.dot(p) + offset) / normal.norm(); }
};

/// Right-handed frame of a plane: origin on the plane, u and v spanning it, n its unit normal
/// (pointing to the removed side); cap triangles are counter-clockwise in (u, v).
struct PlaneFrame {
  Vec3 origin, u, v, n;
  Vec2 to2d(const Vec3& p) const { return Vec2((p - origin).dot(u), (p - origin).dot(v)); }
  Vec3 to3d(const Vec2& q) const { return origin + q.x() * u + q.y() * v; }
};

/// The frame of a plane; throws Error(InvalidArgument) for a zero or non-finite normal/offset.
PlaneFrame planeFrame(const Plane& plane);

}  // namespace cutaway::geometry
