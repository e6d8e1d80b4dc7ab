#include "cutaway/cut/cap_texture.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "cutaway/error.h"

namespace cutaway::cut {

namespace {

// Paper's pixel lookup: index = floor(t * size) with t = (max - p) / (max - min), clamped.
int pixelIndex(double maxv, double minv, double p, int size) {
  const double t = (maxv - p) / std::max(maxv - minv, 1e-300);
  return std::clamp(int(std::floor(t * size)), 0, size - 1);
}

Color pixel(const io::Image& img, int row, int col) {
  const auto* p = img.pixel(col, row);
  return Color{p[0] / 255.f, p[1] / 255.f, p[2] / 255.f, p[3] / 255.f};
}

}  // namespace

std::array<double, 3> orthoWeights(const OrthoImages& im, const Vec3& p) {
  const Vec3 lo = im.bounds.lo, hi = im.bounds.hi;
  // t_q in [0, 1]: 0.5 on the image plane through the center, 0 or 1 on the box faces.
  auto t = [&](int q) { return std::clamp((hi[q] - p[q]) / std::max(hi[q] - lo[q], 1e-300), 0.0, 1.0); };
  const double tz = t(2), ty = t(1), tx = t(0);
  auto tent = [](double v) { return 1.0 - std::abs(1.0 - 2.0 * v); };
  const double fz = tent(tz), fy = tent(ty), fx = tent(tx);
  std::array<double, 3> w{};
  if (im.blend == ImageBlend::InverseDistance) {
    // Squared distances to the three image planes (0 on a plane, 1 on the faces); squaring
    // rounds off the ridge where the cap crosses another image's plane.
    const double dz = (1 - fz) * (1 - fz), dy = (1 - fy) * (1 - fy), dx = (1 - fx) * (1 - fx);
    w = {dy * dx, dz * dx, dz * dy};
    const double sum = w[0] + w[1] + w[2];
    if (sum > 1e-12) {
      for (auto& v : w) v /= sum;
      return w;
    }
    // On two image planes at once the products vanish; fall back to the paper's weights.
  }
  const double sum = fz + fy + fx;
  if (sum < 1e-12) return {1.0 / 3, 1.0 / 3, 1.0 / 3};  // a box corner
  return {fz / sum, fy / sum, fx / sum};
}

Color sampleOrtho(const OrthoImages& im, const Vec3& p) {
  const Vec3 lo = im.bounds.lo, hi = im.bounds.hi;
  const auto w = orthoWeights(im, p);
  const Color c1 = pixel(im.z, pixelIndex(hi.y(), lo.y(), p.y(), im.z.height), pixelIndex(hi.x(), lo.x(), p.x(), im.z.width));
  const Color c2 = pixel(im.y, pixelIndex(hi.x(), lo.x(), p.x(), im.y.height), pixelIndex(hi.z(), lo.z(), p.z(), im.y.width));
  const Color c3 = pixel(im.x, pixelIndex(hi.y(), lo.y(), p.y(), im.x.height), pixelIndex(hi.z(), lo.z(), p.z(), im.x.width));
  auto mix = [&](float a, float b, float c) { return float(w[0] * a + w[1] * b + w[2] * c); };
  return Color{mix(c1.r, c2.r, c3.r), mix(c1.g, c2.g, c3.g), mix(c1.b, c2.b, c3.b), 1.0f};
}

Eigen::Vector2f CapTexture::uv(const Vec2& q) const {
  const Vec2 size = (hi - lo).cwiseMax(Vec2::Constant(1e-300));
  return Eigen::Vector2f(float((q.x() - lo.x()) / size.x()), float(1.0 - (q.y() - lo.y()) / size.y()));
}

CapTexture textureCap(const geometry::Mesh& mesh, std::uint32_t group, const PlaneFrame& frame, const CapMaterial& material,
                      const CapTextureOptions& options) {
  if (options.columns < 1 || options.columns > 4096 || options.rows < 1 || options.rows > 4096)
    throw Error(ErrorCode::InvalidArgument, "cap texture grid must be 1..4096 on each side, got " + std::to_string(options.columns) +
                                                " x " + std::to_string(options.rows));
  if (material.images) {
    for (const io::Image* img : {&material.images->z, &material.images->y, &material.images->x})
      if (img->width < 1 || img->height < 1) throw Error(ErrorCode::InvalidArgument, "cap texture: an orthogonal image is empty");
  }
  CapTexture tex;
  const int n = options.columns, m = options.rows;
  tex.image = io::Image(n, m);
  bool any = false;
  tex.lo = Vec2(1e300, 1e300);
  tex.hi = Vec2(-1e300, -1e300);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.groups.empty() || mesh.groups[t] != group) continue;
    for (auto v : mesh.triangles[t]) {
      const Vec2 q = frame.to2d(mesh.positions[v]);
      tex.lo = tex.lo.cwiseMin(q);
      tex.hi = tex.hi.cwiseMax(q);
      any = true;
    }
  }
  if (!any) {
    tex.lo = tex.hi = Vec2::Zero();
    return tex;
  }
  const Vec2 size = (tex.hi - tex.lo).cwiseMax(Vec2::Constant(1e-12));
  const double du = size.x() / n, dv = size.y() / m;
  std::vector<char> covered(std::size_t(n) * std::size_t(m), 0);
  // Rasterize the cap triangles: a texel is covered when its center is inside a triangle.
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.groups[t] != group) continue;
    const auto& tri = mesh.triangles[t];
    Vec2 a = frame.to2d(mesh.positions[tri[0]]), b = frame.to2d(mesh.positions[tri[1]]), c = frame.to2d(mesh.positions[tri[2]]);
    const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (std::abs(area) < 1e-300) continue;
    const Vec2 lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
    const int i0 = std::clamp(int(std::floor((lo.x() - tex.lo.x()) / du - 0.5)), 0, n - 1);
    const int i1 = std::clamp(int(std::ceil((hi.x() - tex.lo.x()) / du - 0.5)), 0, n - 1);
    const int j0 = std::clamp(int(std::floor((lo.y() - tex.lo.y()) / dv - 0.5)), 0, m - 1);
    const int j1 = std::clamp(int(std::ceil((hi.y() - tex.lo.y()) / dv - 0.5)), 0, m - 1);
    auto edge = [](const Vec2& p, const Vec2& q, const Vec2& r) { return (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x(); };
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const Vec2 q(tex.lo.x() + (i + 0.5) * du, tex.lo.y() + (j + 0.5) * dv);
        double e0 = edge(a, b, q), e1 = edge(b, c, q), e2 = edge(c, a, q);
        if (area < 0) e0 = -e0, e1 = -e1, e2 = -e2;
        if (e0 >= 0 && e1 >= 0 && e2 >= 0) covered[std::size_t(j) * std::size_t(n) + std::size_t(i)] = 1;
      }
  }
  auto store = [&](int i, int j, const Color& c) {
    // Image rows run top (+v) to bottom.
    auto* p = tex.image.pixel(i, m - 1 - j);
    p[0] = std::uint8_t(std::lround(std::clamp(c.r, 0.f, 1.f) * 255));
    p[1] = std::uint8_t(std::lround(std::clamp(c.g, 0.f, 1.f) * 255));
    p[2] = std::uint8_t(std::lround(std::clamp(c.b, 0.f, 1.f) * 255));
    p[3] = 255;
  };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      if (!covered[std::size_t(j) * std::size_t(n) + std::size_t(i)]) continue;
      ++tex.coveredTexels;
      const Vec3 p = frame.to3d(Vec2(tex.lo.x() + (i + 0.5) * du, tex.lo.y() + (j + 0.5) * dv));
      Color c = material.color;
      if (material.images) {
        c = sampleOrtho(*material.images, p);
      } else if (material.grid) {
        const Vec3 v = material.grid->transform().toVoxel(p);
        const std::uint32_t rgba = material.grid->get(int(std::lround(v.x())), int(std::lround(v.y())), int(std::lround(v.z())));
        c = Color{float(rgba & 255) / 255.f, float((rgba >> 8) & 255) / 255.f, float((rgba >> 16) & 255) / 255.f, 1.f};
      }
      store(i, j, c);
    }
  // Copy edge colors outward so bilinear filtering at the cap outline does not pull in
  // transparent texels.
  for (int pass = 0; pass < options.dilate; ++pass) {
    io::Image next = tex.image;
    for (int y = 0; y < m; ++y)
      for (int x = 0; x < n; ++x) {
        if (tex.image.pixel(x, y)[3] != 0) continue;
        for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= n || yy >= m || tex.image.pixel(xx, yy)[3] == 0) continue;
          std::copy_n(tex.image.pixel(xx, yy), 3, next.pixel(x, y));
          next.pixel(x, y)[3] = 1;  // filled, but still marked as outside the cap
          break;
        }
      }
    tex.image = std::move(next);
  }
  return tex;
}

}  // namespace cutaway::cut
