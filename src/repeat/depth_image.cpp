// CPU depth images of point clouds and meshes (see depth_image.h). A small scan converter of
// our own: the repeat module must not depend on the OpenGL renderer, and a software Z-buffer
// of a few hundred thousand primitives is milliseconds.

#include "cutaway/repeat/depth_image.h"

#include <algorithm>
#include <cmath>

#include "cutaway/error.h"

namespace cutaway::repeat {

namespace {

// A vertex seen through the camera: pixel position and distance along the view axis.
struct ScreenVertex {
  double x = 0, y = 0, depth = 0;
  bool visible = false;
};

ScreenVertex toScreen(const geometry::Camera& camera, const geometry::CameraProjector& projector, const Vec3& forward, const Vec3& p) {
  ScreenVertex v;
  v.depth = (p - camera.eye).dot(forward);
  if (!(v.depth >= camera.zNear && v.depth <= camera.zFar)) return v;
  const Vec3 s = projector.project(p);
  v.x = s.x();
  v.y = s.y();
  v.visible = std::isfinite(v.x) && std::isfinite(v.y);
  return v;
}

// A pixel index from a coordinate, clamped in double first (a far-off point would overflow int).
int pixelIndex(double x, int lo, int hi) { return int(std::clamp(std::floor(x), double(lo), double(hi))); }

void splatPoint(DepthImage& image, const ScreenVertex& v, int side) {
  const int x0 = pixelIndex(v.x - 0.5 * side + 0.5, -side, image.width), y0 = pixelIndex(v.y - 0.5 * side + 0.5, -side, image.height);
  const float d = float(v.depth);
  for (int y = std::max(0, y0); y < std::min(image.height, y0 + side); ++y)
    for (int x = std::max(0, x0); x < std::min(image.width, x0 + side); ++x) image.at(x, y) = std::min(image.at(x, y), d);
}

// Pixel centers inside the triangle (either orientation), depth interpolated in screen space.
void scanTriangle(DepthImage& image, const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c) {
  const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (!(std::abs(area) > 1e-12)) return;
  const int x0 = pixelIndex(std::min({a.x, b.x, c.x}) - 0.5, 0, image.width), x1 = pixelIndex(std::ceil(std::max({a.x, b.x, c.x})), -1, image.width - 1);
  const int y0 = pixelIndex(std::min({a.y, b.y, c.y}) - 0.5, 0, image.height), y1 = pixelIndex(std::ceil(std::max({a.y, b.y, c.y})), -1, image.height - 1);
  const double inv = 1.0 / area;
  for (int y = y0; y <= y1; ++y) {
    const double py = y + 0.5;
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5;
      const double wa = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) * inv;
      const double wb = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) * inv;
      const double wc = 1.0 - wa - wb;
      if (wa < 0 || wb < 0 || wc < 0) continue;
      const float d = float(wa * a.depth + wb * b.depth + wc * c.depth);
      float& cell = image.at(x, y);
      cell = std::min(cell, d);
    }
  }
}

}  // namespace

DepthImage rasterizeDepth(const geometry::Mesh& source, const geometry::Camera& camera, const RasterizeOptions& options) {
  camera.validate();
  if (options.pointPixels < 1 || options.pointPixels > 16)
    throw Error(ErrorCode::InvalidArgument, "the point splat size must be in [1, 16] pixels, got " + std::to_string(options.pointPixels));
  DepthImage image;
  image.width = camera.width;
  image.height = camera.height;
  image.depth.assign(std::size_t(image.width) * std::size_t(image.height), DepthImage::kEmpty);
  const Vec3 forward = camera.forward();
  const geometry::CameraProjector projector(camera);
  std::vector<ScreenVertex> screen(source.positions.size());
  for (std::size_t i = 0; i < screen.size(); ++i) screen[i] = toScreen(camera, projector, forward, source.positions[i]);
  if (source.triangles.empty()) {
    for (const ScreenVertex& v : screen)
      if (v.visible) splatPoint(image, v, options.pointPixels);
    return image;
  }
  for (const Tri& t : source.triangles) {
    const ScreenVertex &a = screen[std::size_t(t[0])], &b = screen[std::size_t(t[1])], &c = screen[std::size_t(t[2])];
    if (a.visible && b.visible && c.visible) scanTriangle(image, a, b, c);
  }
  return image;
}

}  // namespace cutaway::repeat
