#include "cutaway/geometry/plane.h"

#include <cmath>

#include "cutaway/error.h"

namespace cutaway::geometry {

PlaneFrame planeFrame(const Plane& plane) {
  const double len = plane.normal.norm();
  if (!plane.normal.allFinite() || !std::isfinite(plane.offset) || !(len > 0))
    throw Error(ErrorCode::InvalidArgument, "cut plane must have a finite, non-zero normal and a finite offset");
  PlaneFrame f;
  f.n = plane.normal / len;
  f.origin = -plane.offset / len * f.n;
  // u along the axis least aligned with n, for a well-conditioned frame.
  Vec3 axis = std::abs(f.n.x()) < 0.6 ? Vec3::UnitX() : (std::abs(f.n.y()) < 0.6 ? Vec3::UnitY() : Vec3::UnitZ());
  f.u = (axis - axis.dot(f.n) * f.n).normalized();
  f.v = f.n.cross(f.u);
  return f;
}

}  // namespace cutaway::geometry
