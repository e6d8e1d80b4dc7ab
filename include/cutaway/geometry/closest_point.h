#pragma once
/// Closest points on simplices (Ericson, Real-Time Collision Detection, 5.1.5).

#include "cutaway/geometry/types.h"

namespace cutaway::geometry {

/// The point of triangle (a, b, c) nearest to p; degenerate triangles give a point of their
/// segment or vertex.
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace cutaway::geometry
