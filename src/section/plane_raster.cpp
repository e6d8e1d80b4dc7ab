#include "cutaway/section/plane_raster.h"

#include <cmath>

#include "cutaway/geometry/stroke.h"
#include "cutaway/parallel.h"

namespace cutaway::section {

double PlaneRaster::sample(const Vec2& p, double outside) const {
  const Vec2 q = (p - lo) / cell;
  if (!(q.x() >= 0 && q.y() >= 0 && q.x() <= nx - 1 && q.y() <= ny - 1)) return outside;
  const int i = std::min(int(q.x()), std::max(nx - 2, 0)), j = std::min(int(q.y()), std::max(ny - 2, 0));
  const double tx = nx > 1 ? q.x() - i : 0, ty = ny > 1 ? q.y() - j : 0;
  auto v = [&](int a, int b) { return double(values[std::size_t(std::min(a, nx - 1)) + std::size_t(nx) * std::size_t(std::min(b, ny - 1))]); };
  return (1 - ty) * ((1 - tx) * v(i, j) + tx * v(i + 1, j)) + ty * ((1 - tx) * v(i, j + 1) + tx * v(i + 1, j + 1));
}

PlaneRaster signedDistanceRaster(const std::vector<Vec2>& pointsIn, bool closed, const Vec2& lo, const Vec2& hi, double cell) {
  PlaneRaster r;
  r.lo = lo;
  r.cell = cell;
  r.nx = std::max(1, int(std::ceil((hi.x() - lo.x()) / cell)) + 1);
  r.ny = std::max(1, int(std::ceil((hi.y() - lo.y()) / cell)) + 1);
  r.values.resize(std::size_t(r.nx) * std::size_t(r.ny));
  // Two cells per segment is as fine as the raster resolves.
  std::vector<Vec2> pts = geometry::Stroke(pointsIn, closed).resampled(2 * cell).points();
  std::vector<Vec2> loop = pts;  // the region that is negative, as a closed polygon
  if (!closed) {
    const double far = 4 * ((hi - lo).norm() + (pts.front() - lo).norm() + (pts.back() - lo).norm());
    const Vec2 d0 = (pts[1] - pts[0]).normalized(), d1 = (pts.back() - pts[pts.size() - 2]).normalized();
    const Vec2 e0 = pts.front() - far * d0, e1 = pts.back() + far * d1;
    const Vec2 chord = (e1 - e0).normalized(), left(-chord.y(), chord.x());
    pts.insert(pts.begin(), e0);
    pts.push_back(e1);
    loop = pts;
    loop.push_back(e1 + far * left);
    loop.push_back(e0 + far * left);
  }
  const std::size_t segments = closed ? pts.size() : pts.size() - 1;
  parallelFor(std::size_t(r.ny), [&](std::size_t j) {
    const double y = lo.y() + double(j) * cell;
    std::vector<double> xs;
    geometry::appendCrossings(loop, y, xs);
    for (int i = 0; i < r.nx; ++i) {
      const Vec2 p(lo.x() + i * cell, y);
      double d = 1e300;
      for (std::size_t s = 0; s < segments; ++s) d = std::min(d, geometry::nearestOnSegment(p, pts[s], pts[(s + 1) % pts.size()]).distance);
      r.values[std::size_t(i) + std::size_t(r.nx) * j] = float(geometry::insideEvenOdd(xs, p.x()) ? -d : d);
    }
  });
  return r;
}

geometry::Box2 planeFootprint(const volume::DenseField& d, const geometry::PlaneFrame& f) {
  geometry::Box2 box;
  const Vec3 lo = d.transform.origin, hi = d.transform.toWorld((d.dims - volume::Index3::Ones()).cast<double>());
  for (int c = 0; c < 8; ++c) box.extend(f.to2d(Vec3((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z())));
  return box;
}

}  // namespace cutaway::section
