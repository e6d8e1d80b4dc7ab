#include "view_navigation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace cutaway::studio {

namespace {

struct Frame {
  Vec3 right, up, back;
};

Frame frameOf(const geometry::Camera& c) {
  Frame f;
  f.back = (c.eye - c.target).normalized();
  f.right = c.up.cross(f.back);
  if (f.right.norm() < 1e-9) f.right = f.back.unitOrthogonal();
  f.right.normalize();
  f.up = f.back.cross(f.right);
  return f;
}

}  // namespace

void orbit(geometry::Camera& camera, double dxPx, double dyPx, OrbitMode mode) {
  const double radPerPx = 0.4 * M_PI / 180.0;
  const Frame f = frameOf(camera);
  if (mode == OrbitMode::Trackball) {
    const Eigen::AngleAxisd yaw(-dxPx * radPerPx, f.up), pitch(-dyPx * radPerPx, f.right);
    const Mat3 r = (yaw * pitch).toRotationMatrix();
    camera.eye = camera.target + r * (camera.eye - camera.target);
    camera.up = r * f.up;
    return;
  }
  // Turntable: azimuth about +y, elevation kept within 1 degree of the poles.
  const Vec3 worldUp(0, 1, 0);
  const double distance = (camera.eye - camera.target).norm();
  const double limit = (90.0 - 1.0) * M_PI / 180.0;
  double elevation = std::asin(std::clamp(f.back.dot(worldUp), -1.0, 1.0));
  // Straight down or up the axis, the azimuth comes from the view's up instead.
  const Vec3 level = std::abs(elevation) < limit ? f.back : (elevation > 0 ? -f.up : f.up);
  double azimuth = std::atan2(level.x(), level.z());
  azimuth -= dxPx * radPerPx;
  elevation = std::clamp(elevation + dyPx * radPerPx, -limit, limit);
  const Vec3 back(std::cos(elevation) * std::sin(azimuth), std::sin(elevation), std::cos(elevation) * std::cos(azimuth));
  camera.eye = camera.target + distance * back;
  camera.up = (worldUp - worldUp.dot(back) * back).normalized();
}

Vec3 presetDirection(ViewPreset preset) {
  switch (preset) {
    case ViewPreset::Front: return Vec3(0, 0, 1);
    case ViewPreset::Back: return Vec3(0, 0, -1);
    case ViewPreset::Right: return Vec3(1, 0, 0);
    case ViewPreset::Left: return Vec3(-1, 0, 0);
    case ViewPreset::Top: return Vec3(0, 1, 0);
    case ViewPreset::Bottom: return Vec3(0, -1, 0);
    case ViewPreset::Iso: return Vec3(1, 1, 1).normalized();
  }
  return Vec3(0, 0, 1);
}

void viewPreset(geometry::Camera& camera, ViewPreset preset, const Vec3& lo, const Vec3& hi) {
  const Vec3 back = presetDirection(preset);
  const double distance = (camera.eye - camera.target).norm();
  camera.eye = camera.target + distance * back;
  camera.up = preset == ViewPreset::Top ? Vec3(0, 0, -1) : preset == ViewPreset::Bottom ? Vec3(0, 0, 1) : Vec3(0, 1, 0);
  camera.up = (camera.up - camera.up.dot(back) * back).normalized();
  if ((lo.array() <= hi.array()).all()) frameBox(camera, lo, hi);
}

void pan(geometry::Camera& camera, double dxPx, double dyPx) {
  const Frame f = frameOf(camera);
  const double distance = (camera.eye - camera.target).norm();
  const double worldPerPx = camera.projection == geometry::Projection::Orthographic
                                ? camera.orthoHeight / camera.height
                                : 2.0 * distance * std::tan(0.5 * camera.fovYDeg * M_PI / 180.0) / camera.height;
  const Vec3 delta = (-dxPx * f.right + dyPx * f.up) * worldPerPx;
  camera.eye += delta;
  camera.target += delta;
}

void zoom(geometry::Camera& camera, double steps) {
  const double factor = std::pow(0.88, steps);
  if (camera.projection == geometry::Projection::Orthographic) {
    camera.orthoHeight = std::clamp(camera.orthoHeight * factor, 1e-4, 1e5);
    return;
  }
  const Vec3 back = camera.eye - camera.target;
  const double d = std::clamp(back.norm() * factor, 1e-4, 1e5);
  camera.eye = camera.target + back.normalized() * d;
  camera.zFar = std::max(camera.zFar, 4.0 * d);
}

void frameBox(geometry::Camera& camera, const Vec3& lo, const Vec3& hi) {
  const Frame f = frameOf(camera);
  const Vec3 center = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * (hi - lo).norm(), 1e-6);
  const double tanY = std::tan(0.5 * camera.fovYDeg * M_PI / 180.0);
  const double tanMin = tanY * std::min(1.0, double(camera.width) / double(camera.height));
  const double distance = 1.1 * radius / std::sin(std::atan(tanMin));
  camera.target = center;
  camera.eye = center + distance * f.back;
  camera.up = f.up;
  camera.orthoHeight = 2.2 * radius;
  camera.zNear = std::max(1e-4, 0.01 * distance);
  camera.zFar = distance + 10.0 * radius;
}

geometry::Camera interpolateCamera(const geometry::Camera& a, const geometry::Camera& b, double t) {
  if (t <= 0) return a;
  if (t >= 1) return b;
  const Frame fa = frameOf(a), fb = frameOf(b);
  Mat3 ra, rb;
  ra << fa.right, fa.up, fa.back;
  rb << fb.right, fb.up, fb.back;
  const Eigen::Quaterniond q = Eigen::Quaterniond(ra).slerp(t, Eigen::Quaterniond(rb));
  const Mat3 r = q.toRotationMatrix();
  geometry::Camera c = b;
  c.target = (1 - t) * a.target + t * b.target;
  const double da = (a.eye - a.target).norm(), db = (b.eye - b.target).norm();
  const double d = std::exp((1 - t) * std::log(da) + t * std::log(db));
  c.eye = c.target + d * r.col(2);
  c.up = r.col(1);
  c.orthoHeight = (1 - t) * a.orthoHeight + t * b.orthoHeight;
  c.zNear = std::min(a.zNear, b.zNear);
  c.zFar = std::max(a.zFar, b.zFar);
  return c;
}

double easeInOut(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t < 0.5 ? 4 * t * t * t : 1 - std::pow(-2 * t + 2, 3) / 2;
}

void CameraAnimation::start(const geometry::Camera& from, const geometry::Camera& to, double now, double seconds) {
  mFrom = from;
  mTo = to;
  mStart = now;
  mSeconds = std::max(seconds, 1e-3);
  mActive = true;
}

geometry::Camera CameraAnimation::at(double now) {
  const double t = (now - mStart) / mSeconds;
  if (t >= 1) {
    mActive = false;
    return mTo;
  }
  return interpolateCamera(mFrom, mTo, easeInOut(t));
}

}  // namespace cutaway::studio
