// Strokes on the screen to copy-paste data (see handle_strokes.h).

#include "cutaway/repeat/handle_strokes.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "cutaway/error.h"

namespace cutaway::repeat {

namespace {

// The parameter s of the point of line (c, a) nearest the line (o, d); nullopt when parallel.
std::optional<double> nearestOnLine(const Vec3& c, const Vec3& a, const Vec3& o, const Vec3& d) {
  const Vec3 w = c - o;
  const double aa = a.dot(a), ad = a.dot(d), dd = d.dot(d), aw = a.dot(w), dw = d.dot(w);
  const double den = aa * dd - ad * ad;
  if (!(std::abs(den) > 1e-12 * aa * dd)) return std::nullopt;
  return (ad * dw - dd * aw) / den;
}

// Where the ray through pixel p meets the plane through `point` with normal `n`, if ahead.
std::optional<Vec3> onPlane(const geometry::Camera& camera, const Vec2& p, const Vec3& point, const Vec3& n) {
  const geometry::Ray ray = camera.ray(p.x(), p.y());
  const double den = ray.direction.dot(n);
  if (!(std::abs(den) > 1e-9)) return std::nullopt;
  const double t = (point - ray.origin).dot(n) / den;
  if (!(t > 0) || !std::isfinite(t)) return std::nullopt;
  return ray.origin + t * ray.direction;
}

}  // namespace

std::pair<double, double> strokeAxisSpan(const Alignment& alignment, Axis axis, const geometry::Camera& camera, const geometry::Stroke& stroke) {
  stroke.validate(2);
  camera.validate();
  // The aligned frame's axis in world coordinates: x_world = R^T (x_aligned - t).
  const Mat3 back = alignment.rotation.transpose();
  const Vec3 origin = back * (-alignment.translation), direction = back.col(axis == Axis::X ? 0 : 1), facing = back.col(2);
  double ends[2];
  for (int e = 0; e < 2; ++e) {
    const Vec2& p = e == 0 ? stroke.points().front() : stroke.points().back();
    const geometry::Ray ray = camera.ray(p.x(), p.y());
    // Where the ray crosses the source's own plane (its two largest axes: the fence's face);
    // seen edge-on, the axis point nearest the ray.
    const double den = ray.direction.dot(facing);
    if (std::abs(den) > 0.05) {
      const Vec3 hit = ray.origin + ((origin - ray.origin).dot(facing) / den) * ray.direction;
      ends[e] = (hit - origin).dot(direction);
      continue;
    }
    const auto s = nearestOnLine(origin, direction, ray.origin, ray.direction);
    if (!s) throw Error(ErrorCode::InvalidArgument, "the stroke over the repeated part looks along the source's axis: turn the view");
    ends[e] = *s;
  }
  return {std::min(ends[0], ends[1]), std::max(ends[0], ends[1])};
}

Handles handlesFromStrokes(const geometry::Camera& camera, const geometry::Stroke& path, const geometry::Stroke& vertical, double groundHeight,
                           const Vec3& upIn) {
  camera.validate();
  path.validate(2);
  vertical.validate(2);
  if (!(upIn.norm() > 0) || !upIn.allFinite()) throw Error(ErrorCode::InvalidArgument, "the up direction must be a nonzero vector");
  const Vec3 up = upIn.normalized();
  Handles h;
  h.up = up;
  const Vec3 ground = groundHeight * up;
  for (const Vec2& p : path.points())
    if (const auto x = onPlane(camera, p, ground, up)) h.path.push_back(*x);
  if (h.path.size() < 2)
    throw Error(ErrorCode::InvalidStroke, "the path stroke does not lie on the ground: fewer than 2 of its points look down onto it");
  // The vertical handle stands on the path's end nearer where the vertical stroke starts.
  const Vec2 start = vertical.points().front();
  const Vec3 sa = camera.project(h.path.front()), sb = camera.project(h.path.back());
  const Vec3 foot = (sa.head<2>() - start).norm() <= (sb.head<2>() - start).norm() ? h.path.front() : h.path.back();
  Vec3 facing = camera.forward() - camera.forward().dot(up) * up;
  if (facing.norm() < 1e-9) throw Error(ErrorCode::InvalidArgument, "the vertical handle cannot be drawn looking straight down: turn the view");
  facing.normalize();
  double rise = 0;
  for (const Vec2& p : vertical.points())
    if (const auto x = onPlane(camera, p, foot, facing)) rise = std::max(rise, (*x - foot).dot(up));
  if (!(rise > 0)) throw Error(ErrorCode::InvalidArgument, "the vertical stroke does not rise above the path's end: draw it upward from one end");
  h.verticalFrom = foot;
  h.verticalTo = foot + rise * up;
  return h;
}

}  // namespace cutaway::repeat
