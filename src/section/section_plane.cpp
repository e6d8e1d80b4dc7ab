#include "cutaway/section/section_plane.h"

#include <cmath>

#include "cutaway/error.h"
#include "cutaway/geometry/planar.h"

namespace cutaway::section {

Plane splitPlane(const geometry::Camera& camera, const geometry::Stroke& stroke, int side) {
  stroke.validate(2);
  camera.validate();
  const Vec2 a = stroke.points().front(), b = stroke.points().back();
  const double span = (b - a).norm();
  if (span < 4.0) throw Error(ErrorCode::InvalidStroke, "the split stroke is " + std::to_string(span) + " pixels end to end; draw a line across the model");
  double worst = 0;
  for (const Vec2& p : stroke.points()) worst = std::max(worst, geometry::nearestOnSegment(p, a, b).distance);
  if (worst > kStraightTolerance * span)
    throw Error(ErrorCode::InvalidStroke, "the split stroke is not straight: it strays " + std::to_string(int(std::lround(worst))) +
                                              " pixels from the line between its ends (at most " + std::to_string(int(kStraightTolerance * 100)) + "% of its length)");
  // Three points of the plane: both ends at the target's depth, and the first end deeper.
  const double depth = camera.project(camera.target).z();
  const Vec3 p0 = camera.unproject(Vec3(a.x(), a.y(), depth)), p1 = camera.unproject(Vec3(b.x(), b.y(), depth));
  const geometry::Ray r = camera.ray(a.x(), a.y());
  Vec3 n = (p1 - p0).cross(r.direction);
  if (!(n.norm() > 0) || !n.allFinite()) throw Error(ErrorCode::InvalidStroke, "the split stroke gives no plane in this view");
  n.normalize();
  // Orient n toward the stroke's left as the user sees it: screen left of d is (dy, -dx).
  const Vec2 d = (b - a) / span, mid = 0.5 * (a + b);
  const Vec2 leftPixel = mid + 20.0 * Vec2(d.y(), -d.x());
  const Vec3 left = camera.unproject(Vec3(leftPixel.x(), leftPixel.y(), depth));
  if (n.dot(left - p0) < 0) n = -n;
  if (side < 0) n = -n;
  return Plane{n, -n.dot(p0)};
}

geometry::Stroke splitLine(const geometry::Stroke& stroke) {
  stroke.validate(2);
  return geometry::Stroke({stroke.points().front(), stroke.points().back()});
}

std::vector<Vec3> strokeOnPlane(const geometry::Camera& camera, const geometry::Stroke& stroke, const Plane& plane) {
  const PlaneFrame f = geometry::planeFrame(plane);
  std::vector<Vec3> out;
  out.reserve(stroke.size());
  for (std::size_t i = 0; i < stroke.size(); ++i) {
    const Vec2& p = stroke.points()[i];
    const geometry::Ray r = camera.ray(p.x(), p.y());
    const double den = r.direction.dot(f.n);
    const double t = std::abs(den) > 1e-9 ? (f.origin - r.origin).dot(f.n) / den : -1.0;
    if (!(t >= 0) || !std::isfinite(t))
      throw Error(ErrorCode::InvalidStroke, "stroke point " + std::to_string(i) + " (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) +
                                                ") does not look onto the section plane");
    out.push_back(r.origin + t * r.direction);
  }
  return out;
}

geometry::Camera sectionCamera(const geometry::Camera& camera, const Plane& plane) {
  const PlaneFrame f = geometry::planeFrame(plane);
  geometry::Camera c = camera;
  const double dist = (camera.eye - camera.target).norm();
  c.target = camera.target - f.n * f.n.dot(camera.target - f.origin);
  c.eye = c.target + dist * f.n;
  const Vec3 view = -f.n;
  Vec3 up = camera.up - camera.up.dot(view) * view;
  if (up.norm() < 0.3) up = camera.forward() - camera.forward().dot(view) * view;
  if (up.norm() < 1e-6) up = f.v;
  c.up = up.normalized();
  return c;
}

PlaneFrame sectionFrame(const Plane& plane) { return geometry::planeFrame(plane); }

}  // namespace cutaway::section
