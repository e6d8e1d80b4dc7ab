#include "cutaway/sketch/extrude.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "cutaway/error.h"
#include "cutaway/geometry/bilinear.h"
#include "cutaway/geometry/planar.h"
#include "cutaway/sketch/inflate.h"
#include "cutaway/sketch/sketch_volume.h"
#include "cutaway/volume/brick_update.h"

namespace cutaway::sketch {

using volume::ScalarGrid;

namespace {

// The first point where the ray enters the zero level of the grid's distance field.
bool rayHit(const ScalarGrid& grid, const geometry::Ray& ray, Vec3& hit) {
  // A ray of a degenerate camera (not finite, or no direction) hits nothing; found by the replay
  // fuzzing, where it marched forever.
  if (!ray.origin.allFinite() || !ray.direction.allFinite() || !(ray.direction.norm() > 0)) return false;
  const geometry::Box3 box = grid.bounds();
  double t0 = 0, t1 = 1e300;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(ray.direction[a]) < 1e-300) {
      if (ray.origin[a] < box.lo[a] || ray.origin[a] > box.hi[a]) return false;
      continue;
    }
    double ta = (box.lo[a] - ray.origin[a]) / ray.direction[a], tb = (box.hi[a] - ray.origin[a]) / ray.direction[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return false;
  const double step = 0.5 * grid.transform().voxelSize;
  double prevT = t0, prev = grid.sample(ray.origin + t0 * ray.direction);
  // The box's span in steps (a few thousand); a bound, since t += step stops moving t that is
  // far larger than the step.
  const double steps = (t1 - t0) / step + 2;
  double taken = 0;
  for (double t = t0 + step; t <= t1 + step && taken <= steps; t += step, ++taken) {
    const double v = grid.sample(ray.origin + t * ray.direction);
    if (prev >= 0 && v < 0) {
      double lo = prevT, hi = t;
      for (int k = 0; k < 30; ++k) {
        const double mid = 0.5 * (lo + hi);
        (grid.sample(ray.origin + mid * ray.direction) < 0 ? hi : lo) = mid;
      }
      hit = ray.origin + hi * ray.direction;
      return true;
    }
    prev = v;
    prevT = t;
  }
  return false;
}

// Screen point -> world point on the plane through `anchor` facing the camera.
Vec3 onDrawingPlane(const geometry::Camera& camera, const Vec2& px, const Vec3& anchor) {
  const geometry::Ray r = camera.ray(px.x(), px.y());
  const Vec3 n = camera.forward();
  const double t = (anchor - r.origin).dot(n) / r.direction.dot(n);
  return r.origin + t * r.direction;
}

Vec2 toScreen(const geometry::Camera& camera, const Vec3& x) {
  const Vec3 s = camera.project(x);
  return Vec2(s.x(), s.y());
}

// Adds or subtracts an inflated screen region, drawn through `camera` on the plane through `anchor`.
void applyInflated(ScalarGrid& grid, const std::vector<geometry::Stroke>& outline, double thickness, const geometry::Camera& camera,
                   const Vec3& anchor, bool subtract) {
  InflateOptions io;
  io.thickness = std::clamp(thickness, 0.05, 10.0);
  const HeightField field = inflate(outline, io);
  if (!subtract) {
    addInflated(grid, field, camera, anchor);
    return;
  }
  // Subtraction is union on the complement: max(phi, -shape).
  ScalarGrid shape(grid.dims(), grid.background(), grid.transform());
  addInflated(shape, field, camera, anchor);
  for (std::size_t b = 0; b < grid.brickCount(); ++b) {
    if (shape.brickUniform(b) && shape.brickValue(b) >= grid.background()) continue;  // the shape is far from here
    auto& dst = grid.writableBrick(b);
    const auto* src = shape.brickData(b);
    for (int o = 0; o < ScalarGrid::kBrickVoxels; ++o) dst[std::size_t(o)] = std::max(dst[std::size_t(o)], -(src ? (*src)[std::size_t(o)] : shape.brickValue(b)));
  }
  grid.compact();
}

}  // namespace

SurfaceContour projectOntoSurface(const ScalarGrid& grid, const geometry::Stroke& stroke, const geometry::Camera& camera) {
  stroke.validate(3);
  // A contour drawn past its start is taken as its loop; one that crosses itself is refused.
  const geometry::ClosedLoop closed = geometry::closeLoop(stroke);
  if (closed.crossing) geometry::throwSelfCrossing("the contour", *closed.crossing);
  geometry::Stroke s = closed.loop;
  s = s.resampled(std::max(s.length() / 200.0, 2.0));
  SurfaceContour c;
  for (std::size_t i = 0; i < s.size(); ++i) {
    Vec3 hit;
    const Vec2& px = s.points()[i];
    if (!rayHit(grid, camera.ray(px.x(), px.y()), hit))
      throw Error(ErrorCode::InvalidStroke, "the contour leaves the surface near " + pixelText({px.x(), px.y()}) + "; draw it on the model", {px.x(), px.y()});
    c.points.push_back(hit);
  }
  c.center = Vec3::Zero();
  for (const auto& p : c.points) c.center += p;
  c.center /= double(c.points.size());
  Mat3 cov = Mat3::Zero();
  for (const auto& p : c.points) cov += (p - c.center) * (p - c.center).transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
  c.normal = eig.eigenvectors().col(0).normalized();
  c.minor = eig.eigenvectors().col(1).normalized();
  c.major = eig.eigenvectors().col(2).normalized();
  const Vec3 toViewer = camera.projection == geometry::Projection::Perspective ? Vec3(camera.eye - c.center) : Vec3(-camera.forward());
  if (c.normal.dot(toViewer) < 0) c.normal = -c.normal;
  c.minor = c.normal.cross(c.major);  // right-handed (major, minor, normal)
  for (const auto& p : c.points) {
    c.majorHalf = std::max(c.majorHalf, std::abs((p - c.center).dot(c.major)));
    c.minorHalf = std::max(c.minorHalf, std::abs((p - c.center).dot(c.minor)));
  }
  if (c.majorHalf <= 0) throw Error(ErrorCode::InvalidStroke, "the contour has no extent on the surface");
  return c;
}

geometry::Camera cameraForExtrusion(const geometry::Camera& camera, const SurfaceContour& contour) {
  geometry::Camera c = camera;
  const double dist = (camera.eye - camera.target).norm();
  // Look along the minor axis, from the side nearer the old eye: the contour appears edge-on.
  Vec3 dir = contour.minor;
  if (dir.dot(camera.eye - contour.center) < 0) dir = -dir;
  c.target = contour.center;
  c.eye = contour.center + dist * dir;
  c.up = contour.normal;
  return c;
}

std::pair<Vec2, Vec2> contourEnds(const geometry::Camera& camera, const SurfaceContour& contour) {
  return {toScreen(camera, contour.center - contour.majorHalf * contour.major), toScreen(camera, contour.center + contour.majorHalf * contour.major)};
}

bool isExtrusionStroke(const geometry::Camera& camera, const SurfaceContour& contour, const geometry::Stroke& second, double tol) {
  if (second.size() < 2) return false;
  const auto [a, b] = contourEnds(camera, contour);
  const Vec2 s = second.points().front(), e = second.points().back();
  return ((s - a).norm() < tol && (e - b).norm() < tol) || ((s - b).norm() < tol && (e - a).norm() < tol);
}

int extrude(ScalarGrid& grid, const SurfaceContour& contour, const geometry::Camera& cam, const geometry::Stroke& silhouette) {
  silhouette.validate(2);
  const auto& sp = silhouette.points();
  Vec2 up = toScreen(cam, contour.center + contour.majorHalf * contour.normal) - toScreen(cam, contour.center);
  if (up.norm() < 1e-9) throw Error(ErrorCode::InvalidArgument, "extrude: the silhouette camera looks along the contour's normal");
  const double depthPx = up.norm() * 0.6;
  up.normalize();
  // Inward when the stroke runs mostly below the edge-on contour, into the object; outward
  // (drawn in the air above the surface) it adds. A stroke through the whole object is inward.
  const Vec2 base = toScreen(cam, contour.center);
  double side = 0;
  for (const auto& q : sp) side += (q - base).dot(up);
  const bool inward = side < 0;
  // Close the silhouette behind the contour: into the object for a protuberance, out into the
  // air for a dent, so the shape has full thickness where it meets the surface.
  const Vec2 back = (inward ? 1.0 : -1.0) * depthPx * up;
  std::vector<Vec2> poly = sp;
  poly.push_back(sp.back() + back);
  poly.push_back(sp.front() + back);
  const double thickness = std::clamp(contour.minorHalf / contour.majorHalf, 0.2, 1.0);
  applyInflated(grid, {geometry::Stroke(poly, true)}, thickness, cam, contour.center, inward);
  return inward ? -1 : 1;
}

void loopExtrude(ScalarGrid& grid, const SurfaceContour& contour, const geometry::Camera& cam, const geometry::Stroke& loop) {
  loop.validate(3);
  const double thickness = std::clamp(contour.minorHalf / contour.majorHalf, 0.2, 1.0);
  applyInflated(grid, {geometry::Stroke(loop.points(), true)}, thickness, cam, contour.center, true);
}

namespace {

// Signed distance (world units, negative inside) of a point to a set of 2D contours by the
// even-odd rule, sampled once on a grid over their box.
struct RegionField {
  Vec2 lo;
  double cell = 1;
  int nx = 0, ny = 0;
  std::vector<double> d;
  double at(const Vec2& q) const { return geometry::sampleBilinear(d, nx, ny, lo, cell, q, 1e9); }
};

RegionField regionField(const std::vector<std::vector<Vec2>>& loops, double cell) {
  RegionField f;
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& l : loops)
    for (const auto& p : l) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  f.cell = cell;
  f.lo = lo - Vec2::Constant(4 * cell);
  f.nx = int(std::ceil((hi.x() - lo.x()) / cell)) + 9;
  f.ny = int(std::ceil((hi.y() - lo.y()) / cell)) + 9;
  f.d.assign(std::size_t(f.nx) * std::size_t(f.ny), 0);
  std::vector<double> xs;
  for (int j = 0; j < f.ny; ++j) {
    xs.clear();
    for (const auto& l : loops) geometry::appendCrossings(l, f.lo.y() + cell * j, xs);
    for (int i = 0; i < f.nx; ++i) {
      const Vec2 q = f.lo + cell * Vec2(i, j);
      double best = 1e300;
      for (const auto& l : loops)
        for (std::size_t k = 0; k < l.size(); ++k) best = std::min(best, geometry::nearestOnSegment(q, l[k], l[(k + 1) % l.size()]).distance);
      f.d[std::size_t(j) * std::size_t(f.nx) + std::size_t(i)] = geometry::insideEvenOdd(xs, q.x()) ? -best : best;
    }
  }
  return f;
}

// Adds (or subtracts) the sweep of a 2D region (in the contour frame) along a 3D path with
// rotation-minimizing frames.
void sweepRegion(ScalarGrid& grid, const RegionField& region, const std::vector<Vec3>& path, const std::vector<Mat3>& frames,
                 double radius, bool subtract) {
  const double band = kBandVoxels * grid.transform().voxelSize;
  geometry::Box3 box;
  for (const auto& p : path) box.extend(p);
  box.lo -= Vec3::Constant(radius + 2 * band);
  box.hi += Vec3::Constant(radius + 2 * band);
  const double vs = grid.transform().voxelSize;
  for (std::size_t b = 0; b < grid.brickCount(); ++b) {
    const volume::Index3 base = grid.brickCoord(b) * ScalarGrid::kBrickSize;
    const Vec3 lo = grid.transform().toWorld(base.cast<double>()), hi = lo + Vec3::Constant(vs * (ScalarGrid::kBrickSize - 1));
    if ((hi.array() < box.lo.array()).any() || (lo.array() > box.hi.array()).any()) continue;
    volume::rewriteBrick(grid, b, [&](const Vec3& x, float v) {
      // Nearest path sample; its frame gives the cross-section coordinates.
      std::size_t best = 0;
      double bestD = 1e300;
      for (std::size_t s = 0; s < path.size(); ++s) {
        const double d = (x - path[s]).squaredNorm();
        if (d < bestD) bestD = d, best = s;
      }
      const Vec3 local = frames[best].transpose() * (x - path[best]);  // (major, minor, along)
      double phi = region.at(Vec2(local.x(), local.y()));
      if (best == 0) phi = std::max(phi, -local.z());                  // flat start cap
      if (best + 1 == path.size()) phi = std::max(phi, local.z());     // flat end cap
      phi = std::clamp(phi, -band, band);
      return subtract ? std::max(v, float(-phi)) : std::min(v, float(phi));
    });
  }
}

}  // namespace

const SurfaceContour& outermostContour(const std::vector<SurfaceContour>& contours) {
  if (contours.empty()) throw Error(ErrorCode::InvalidStroke, "sweep needs at least one contour");
  return *std::max_element(contours.begin(), contours.end(),
                           [](const SurfaceContour& a, const SurfaceContour& b) { return a.majorHalf < b.majorHalf; });
}

void sweep(ScalarGrid& grid, const std::vector<SurfaceContour>& contours, const geometry::Camera& cam, const geometry::Stroke& path) {
  const SurfaceContour& outer = outermostContour(contours);
  path.validate(2);
  // The path on the plane through the contours' center, starting at the center.
  geometry::Stroke p(path.points(), false);
  p = p.resampled(std::max(p.length() / 160.0, 1.0));
  std::vector<Vec3> pts;
  for (const auto& q : p.points()) pts.push_back(onDrawingPlane(cam, q, outer.center));
  const Vec3 shift = outer.center - pts.front();
  for (auto& q : pts) q += shift;
  if (pts.size() < 2) throw Error(ErrorCode::InvalidStroke, "the sweep path is too short");
  // Start a little behind the contour, so the sweep opens the curved surface cleanly.
  const Vec3 back = (pts[0] - pts[1]).normalized() * (0.3 * outer.majorHalf + 2 * grid.transform().voxelSize);
  pts.insert(pts.begin(), pts[0] + back);
  // Rotation-minimizing frames by parallel transport from the contour frame (major, minor, normal).
  std::vector<Mat3> frames(pts.size());
  Vec3 t0 = (pts[1] - pts[0]).normalized();
  Mat3 f;
  f.col(0) = outer.major;
  f.col(1) = outer.minor;
  f.col(2) = outer.normal;
  const Eigen::Quaterniond q0 = Eigen::Quaterniond::FromTwoVectors(outer.normal, t0);
  f = q0.toRotationMatrix() * f;
  for (std::size_t s = 0; s < pts.size(); ++s) {
    const Vec3 t = (pts[std::min(s + 1, pts.size() - 1)] - pts[s == 0 ? 0 : s - 1]).normalized();
    f = Eigen::Quaterniond::FromTwoVectors(f.col(2), t).toRotationMatrix() * f;
    frames[s] = f;
  }
  // Cross sections in the contour frame.
  std::vector<std::vector<Vec2>> loops;
  double radius = 0;
  for (const auto& c : contours) {
    std::vector<Vec2> l;
    for (const auto& x : c.points) {
      const Vec3 d = x - outer.center;
      l.emplace_back(d.dot(outer.major), d.dot(outer.minor));
      radius = std::max(radius, l.back().norm());
    }
    loops.push_back(std::move(l));
  }
  const double cell = std::max(grid.transform().voxelSize * 0.5, radius / 200.0);
  // Pass 1: hollow out the outermost contour's sweep; pass 2: add the regions between contours.
  sweepRegion(grid, regionField({loops[std::size_t(&outer - contours.data())]}, cell), pts, frames, radius, true);
  sweepRegion(grid, regionField(loops, cell), pts, frames, radius, false);
}

}  // namespace cutaway::sketch
