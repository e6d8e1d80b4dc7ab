#include "cutaway/geometry/camera.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "cutaway/error.h"

namespace cutaway::geometry {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw Error(ErrorCode::InvalidArgument, "camera: " + what);
}

bool finite(const Vec3& v) { return v.allFinite(); }

}  // namespace

void Camera::validate() const {
  require(finite(eye), "eye is not finite");
  require(finite(target), "target is not finite");
  require(finite(up), "up is not finite");
  require((target - eye).norm() > 1e-12, "eye and target coincide");
  require(forward().cross(up).norm() > 1e-9, "up is parallel to the view direction");
  require(std::isfinite(fovYDeg) && fovYDeg > 0 && fovYDeg < 180,
          "fov_y_deg must be in (0, 180), got " + std::to_string(fovYDeg));
  require(std::isfinite(orthoHeight) && orthoHeight > 0,
          "ortho_height must be > 0, got " + std::to_string(orthoHeight));
  require(std::isfinite(zNear) && zNear > 0, "near must be > 0, got " + std::to_string(zNear));
  require(std::isfinite(zFar) && zFar > zNear, "far must be > near, got " + std::to_string(zFar));
  require(width >= 1 && width <= 16384, "width must be in [1, 16384], got " + std::to_string(width));
  require(height >= 1 && height <= 16384,
          "height must be in [1, 16384], got " + std::to_string(height));
}

Vec3 Camera::forward() const { return (target - eye).normalized(); }

Mat4 Camera::viewMatrix() const {
  Vec3 f = forward();
  Vec3 s = f.cross(up).normalized();
  Vec3 u = s.cross(f);
  Mat4 m = Mat4::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Mat4 Camera::projectionMatrix() const {
  const double aspect = double(width) / double(height);
  Mat4 p = Mat4::Zero();
  const double n = zNear, f = zFar;
  if (projection == Projection::Perspective) {
    const double t = 1.0 / std::tan(0.5 * fovYDeg * M_PI / 180.0);
    p(0, 0) = t / aspect;
    p(1, 1) = t;
    p(2, 2) = -(f + n) / (f - n);
    p(2, 3) = -2.0 * f * n / (f - n);
    p(3, 2) = -1.0;
  } else {
    const double h = 0.5 * orthoHeight, w = h * aspect;
    p(0, 0) = 1.0 / w;
    p(1, 1) = 1.0 / h;
    p(2, 2) = -2.0 / (f - n);
    p(2, 3) = -(f + n) / (f - n);
    p(3, 3) = 1.0;
  }
  return p;
}

Vec3 Camera::project(const Vec3& world) const {
  Eigen::Vector4d c = projectionMatrix() * viewMatrix() * world.homogeneous();
  Vec3 ndc = c.head<3>() / c.w();
  return Vec3((ndc.x() + 1.0) * 0.5 * width, (1.0 - ndc.y()) * 0.5 * height, (ndc.z() + 1.0) * 0.5);
}

Vec3 Camera::unproject(const Vec3& screen) const {
  Eigen::Vector4d ndc(2.0 * screen.x() / width - 1.0, 1.0 - 2.0 * screen.y() / height,
                      2.0 * screen.z() - 1.0, 1.0);
  Eigen::Vector4d w = (projectionMatrix() * viewMatrix()).inverse() * ndc;
  return w.head<3>() / w.w();
}

namespace {

// What Camera::validate() requires, without building its messages.
bool plausible(const Camera& c) {
  const Vec3 f = c.target - c.eye;
  return c.eye.allFinite() && c.target.allFinite() && c.up.allFinite() && f.norm() > 1e-12 && f.normalized().cross(c.up).norm() > 1e-9 &&
         std::isfinite(c.fovYDeg) && c.fovYDeg > 0 && c.fovYDeg < 180 && std::isfinite(c.orthoHeight) && c.orthoHeight > 0 &&
         std::isfinite(c.zNear) && c.zNear > 0 && std::isfinite(c.zFar) && c.zFar > c.zNear && c.width >= 1 && c.width <= 16384 &&
         c.height >= 1 && c.height <= 16384;
}

}  // namespace

CameraProjector::CameraProjector(const Camera& camera) {
  if (!plausible(camera)) camera.validate();
  mForward = camera.projectionMatrix() * camera.viewMatrix();
  mInverse = mForward.inverse();
  mWidth = camera.width;
  mHeight = camera.height;
}

Vec3 CameraProjector::project(const Vec3& world, double* clipW) const {
  const Eigen::Vector4d c = mForward * world.homogeneous();
  if (clipW) *clipW = c.w();
  const Vec3 ndc = c.head<3>() / c.w();
  return Vec3((ndc.x() + 1.0) * 0.5 * mWidth, (1.0 - ndc.y()) * 0.5 * mHeight, (ndc.z() + 1.0) * 0.5);
}

Vec3 CameraProjector::unproject(const Vec3& screen) const {
  const Eigen::Vector4d ndc(2.0 * screen.x() / mWidth - 1.0, 1.0 - 2.0 * screen.y() / mHeight, 2.0 * screen.z() - 1.0, 1.0);
  const Eigen::Vector4d w = mInverse * ndc;
  return w.head<3>() / w.w();
}

Ray Camera::ray(double x, double y) const {
  Vec3 a = unproject(Vec3(x, y, 0.0));
  Vec3 b = unproject(Vec3(x, y, 1.0));
  return Ray{projection == Projection::Perspective ? eye : a, (b - a).normalized()};
}

Camera Camera::framing(const Vec3& lo, const Vec3& hi, double yawDeg, double pitchDeg, int width,
                       int height, Projection projection) {
  Camera c;
  c.projection = projection;
  c.width = width;
  c.height = height;
  const Vec3 center = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * (hi - lo).norm(), 1e-6);
  const double yaw = yawDeg * M_PI / 180.0, pitch = pitchDeg * M_PI / 180.0;
  const Vec3 dir(std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch));
  c.up = std::abs(dir.y()) > 0.999 ? Vec3(0, 0, -dir.y()) : Vec3(0, 1, 0);
  const Vec3 back = dir;  // camera looks along -back
  const Vec3 right = c.up.cross(back).normalized();
  const Vec3 up = back.cross(right);
  const double aspect = double(width) / double(height);
  const double tanY = std::tan(0.5 * c.fovYDeg * M_PI / 180.0), tanX = tanY * aspect;
  // Fit the eight box corners: corner (x, y, z) in the view frame about the center needs
  // |x| <= (d - z) tanX and |y| <= (d - z) tanY at eye distance d.
  double distance = 0, halfW = 0, halfH = 0;
  for (int i = 0; i < 8; ++i) {
    const Vec3 p((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
    const Vec3 q = p - center;
    const double x = std::abs(q.dot(right)), y = std::abs(q.dot(up)), z = q.dot(back);
    distance = std::max({distance, z + x / tanX, z + y / tanY});
    halfW = std::max(halfW, x);
    halfH = std::max(halfH, y);
  }
  const double margin = 1.08;
  distance = std::max(distance * margin, radius * 1.05);
  c.target = center;
  c.eye = center + distance * back;
  c.zNear = std::max(distance - 2.0 * radius, distance * 1e-3);
  c.zFar = distance + 2.0 * radius;
  c.orthoHeight = 2.0 * margin * std::max({halfH, halfW / aspect, 1e-6});
  return c;
}

void to_json(nlohmann::json& j, const Camera& c) {
  j = nlohmann::json{{"projection", c.projection == Projection::Perspective ? "perspective" : "orthographic"},
                     {"eye", {c.eye.x(), c.eye.y(), c.eye.z()}},
                     {"target", {c.target.x(), c.target.y(), c.target.z()}},
                     {"up", {c.up.x(), c.up.y(), c.up.z()}},
                     {"fov_y_deg", c.fovYDeg},
                     {"ortho_height", c.orthoHeight},
                     {"near", c.zNear},
                     {"far", c.zFar},
                     {"width", c.width},
                     {"height", c.height}};
}

void from_json(const nlohmann::json& j, Camera& c) {
  auto fail = [](const std::string& what) { throw Error(ErrorCode::FileFormat, "camera: " + what); };
  if (!j.is_object()) fail("expected an object");
  auto vec3 = [&](const char* key, Vec3& out) {
    if (!j.contains(key)) return;
    const auto& v = j.at(key);
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
      fail(std::string("field '") + key + "' must be an array of 3 numbers");
    out = Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  };
  auto number = [&](const char* key, auto& out) {
    if (!j.contains(key)) return;
    if (!j.at(key).is_number()) fail(std::string("field '") + key + "' must be a number");
    out = j.at(key).get<std::decay_t<decltype(out)>>();
  };
  Camera r;
  if (j.contains("projection")) {
    const auto& p = j.at("projection");
    if (p == "perspective") r.projection = Projection::Perspective;
    else if (p == "orthographic") r.projection = Projection::Orthographic;
    else fail("field 'projection' must be \"perspective\" or \"orthographic\", got " + p.dump());
  }
  vec3("eye", r.eye);
  vec3("target", r.target);
  vec3("up", r.up);
  number("fov_y_deg", r.fovYDeg);
  number("ortho_height", r.orthoHeight);
  number("near", r.zNear);
  number("far", r.zFar);
  number("width", r.width);
  number("height", r.height);
  try {
    r.validate();
  } catch (const Error& e) {
    throw Error(ErrorCode::FileFormat, e.what());
  }
  c = r;
}

}  // namespace cutaway::geometry
