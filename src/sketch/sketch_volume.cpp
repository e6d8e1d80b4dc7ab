#include "cutaway/sketch/sketch_volume.h"

#include <algorithm>
#include <cmath>

#include "cutaway/error.h"
#include "cutaway/geometry/planar.h"
#include "cutaway/volume/brick_update.h"
#include "cutaway/volume/surface_extraction.h"

namespace cutaway::sketch {

using volume::ScalarGrid;

double pixelSize(const geometry::Camera& camera, const Vec3& x) {
  if (camera.projection == geometry::Projection::Orthographic) return camera.orthoHeight / camera.height;
  const double depth = std::max((x - camera.eye).dot(camera.forward()), camera.zNear);
  return 2.0 * depth * std::tan(0.5 * camera.fovYDeg * M_PI / 180.0) / camera.height;
}

namespace {

// Camera::project with the view-projection matrix built once, for per-voxel use.
struct Projector {
  Mat4 viewProj;
  double w, h;
  explicit Projector(const geometry::Camera& c) : viewProj(c.projectionMatrix() * c.viewMatrix()), w(c.width), h(c.height) {}
  Vec2 operator()(const Vec3& x) const {
    const Eigen::Vector4d q = viewProj * x.homogeneous();
    return Vec2((q.x() / q.w() + 1.0) * 0.5 * w, (1.0 - q.y() / q.w()) * 0.5 * h);
  }
};

// Applies `f(world, oldValue) -> newValue` to every voxel of the bricks that `touches(center,
// halfDiagonal)` does not rule out; a brick whose new values are all equal becomes uniform.
template <class Touches, class F>
std::size_t updateBricks(ScalarGrid& grid, Touches&& touches, F&& f) {
  const double vs = grid.transform().voxelSize;
  const double halfDiag = 0.5 * std::sqrt(3.0) * (ScalarGrid::kBrickSize - 1) * vs;
  std::size_t changed = 0;
  for (std::size_t b = 0; b < grid.brickCount(); ++b) {
    const volume::Index3 base = grid.brickCoord(b) * ScalarGrid::kBrickSize;
    const Vec3 center = grid.transform().toWorld(base.cast<double>() + Vec3::Constant(0.5 * (ScalarGrid::kBrickSize - 1)));
    const int action = touches(center, halfDiag);  // 0 skip, 1 per voxel, 2 whole brick outside
    if (action == 0) continue;
    const float band = float(kBandVoxels * vs);
    if (action == 2) {
      if (grid.brickUniform(b) && grid.brickValue(b) >= band) continue;
      changed += ScalarGrid::kBrickVoxels;
      grid.setBrickUniform(b, band);
      continue;
    }
    changed += volume::rewriteBrick(grid, b, [&](const Vec3& x, float old) { return std::clamp(float(f(x, old)), -band, band); });
  }
  return changed;
}

}  // namespace

ScalarGrid makeSketchGrid(const HeightField& field, const geometry::Camera& camera, const Vec3& anchor, int resolution, double domain) {
  if (resolution < 16 || resolution > volume::kMaxGridResolution)
    throw Error(ErrorCode::InvalidArgument, "resolution must be in [16, " + std::to_string(volume::kMaxGridResolution) + "], got " +
                                                std::to_string(resolution));
  const double s = pixelSize(camera, anchor);
  const Vec2 c = field.origin() + 0.5 * field.cell() * Vec2(field.nx() - 1, field.ny() - 1);
  const double depth = camera.project(anchor).z();
  const Vec3 center = camera.unproject(Vec3(c.x(), c.y(), depth));
  const double extent = std::max({double(field.nx()), double(field.ny())}) * field.cell() * s;
  if (!(domain >= 0) || !std::isfinite(domain)) throw Error(ErrorCode::InvalidArgument, "domain must be a non-negative size, got " + std::to_string(domain));
  const double side = domain > 0 ? domain : 2.0 * std::max(extent, 2.0 * field.maxHeight() * s);
  const double voxel = side / (resolution - 1);
  volume::GridTransform t{center - Vec3::Constant(0.5 * side), voxel};
  return ScalarGrid(volume::Index3(resolution, resolution, resolution), float(kBandVoxels * voxel), t);
}

std::size_t addInflated(ScalarGrid& grid, const HeightField& field, const geometry::Camera& camera, const Vec3& anchor) {
  const Vec3 fwd = camera.forward();
  const Projector screen(camera);
  const Vec2 lo = field.origin(), hi = field.origin() + field.cell() * Vec2(field.nx() - 1, field.ny() - 1);
  const double maxH = field.maxHeight();
  const double band = kBandVoxels * grid.transform().voxelSize;
  return updateBricks(
      grid,
      [&](const Vec3& center, double halfDiag) {
        const double s = pixelSize(camera, center);
        const Vec2 p = screen(center);
        const double r = (halfDiag + band) / s;
        if (p.x() + r < lo.x() || p.y() + r < lo.y() || p.x() - r > hi.x() || p.y() - r > hi.y()) return 0;
        if (std::abs((center - anchor).dot(fwd)) - halfDiag > maxH * s + band) return 0;
        return 1;
      },
      [&](const Vec3& x, float old) {
        const Vec2 p = screen(x);
        const double s = pixelSize(camera, x);
        const double z = std::abs((x - anchor).dot(fwd));
        // Distance-like: the height field's thickness, or the in-plane distance near the outline.
        const double phi = std::max(z - field.at(p) * s, field.distance(p) * s);
        return std::min(double(old), phi);
      });
}

namespace {

// The part a screen stroke marks (a cut's or a deactivation's side), as a field: world units,
// positive in that part, negative outside it.
struct ScreenSide {
  geometry::Stroke extended;
  geometry::Camera camera;
  Projector screen;
  double sign;
  ScreenSide(const geometry::Stroke& stroke, const geometry::Camera& c, int side)
      : extended(geometry::extendToScreenEdges(stroke, c)), camera(c), screen(c), sign(side >= 0 ? 1.0 : -1.0) {}
  double at(const Vec3& x) const { return sign * geometry::leftDistance(extended.points(), screen(x)) * pixelSize(camera, x); }
};

}  // namespace

std::size_t cutScreenRegion(ScalarGrid& grid, const geometry::Stroke& stroke, const geometry::Camera& camera, int side) {
  const ScreenSide part(stroke, camera, side);
  const double band = kBandVoxels * grid.transform().voxelSize;
  return updateBricks(
      grid,
      [&](const Vec3& center, double halfDiag) {
        const double d = part.at(center);
        if (d - halfDiag > band) return 2;
        if (d + halfDiag < -band) return 0;
        return 1;
      },
      [&](const Vec3& x, float old) { return std::max(double(old), part.at(x)); });
}

std::size_t keepHiddenParts(const model::Region& region, const ScalarGrid& before, ScalarGrid& edited) {
  if (region.deactivatedParts.empty()) return 0;
  if (before.dims() != edited.dims() || !(before.transform() == edited.transform()))
    throw Error(ErrorCode::InvalidArgument, "keepHiddenParts: the grids before and after the edit differ in layout");
  std::vector<ScreenSide> hidden;
  for (const auto& m : region.deactivatedParts) hidden.emplace_back(m.stroke, m.camera, m.side);
  const float band = float(kBandVoxels * edited.transform().voxelSize);
  const volume::GridTransform t = edited.transform();
  std::size_t restored = 0;
  for (std::size_t b = 0; b < edited.brickCount(); ++b) {
    const auto* was = before.brickData(b);
    if (was == edited.brickData(b) && (was || before.brickValue(b) == edited.brickValue(b))) continue;  // untouched
    const float wasUniform = before.brickValue(b);
    restored += volume::rewriteBrickAt(edited, b, [&](const volume::Index3& v, float after) {
      constexpr int m = ScalarGrid::kBrickSize - 1;
      const float old = was ? (*was)[std::size_t(ScalarGrid::voxelOffset(v.x() & m, v.y() & m, v.z() & m))] : wasUniform;
      if (!(after > old)) return after;  // added (or unchanged): everywhere
      // Removed: only outside the hidden parts, max(old, -sdf(removed minus hidden)).
      const Vec3 x = t.toWorld(v.cast<double>());
      double outsideHidden = 1e300;
      for (const auto& h : hidden) outsideHidden = std::min(outsideHidden, -h.at(x));
      return std::clamp(std::max(old, float(std::min(double(after), outsideHidden))), -band, band);
    });
  }
  return restored;
}

ScalarGrid activeVolume(const model::Region& region) {
  if (!region.volume) throw Error(ErrorCode::InvalidArgument, "region '" + region.name + "' has no volume");
  ScalarGrid g = *region.volume;
  for (const auto& m : region.deactivatedParts) cutScreenRegion(g, m.stroke, m.camera, m.side);
  return g;
}

geometry::Mesh sketchSurface(const ScalarGrid& grid, int smoothIterations, volume::SurfaceCache* cache) {
  geometry::Mesh m = volume::extractSurface(grid, {}, cache);
  volume::taubinSmooth(m, smoothIterations);
  m.computeNormals();
  return m;
}

CutStrokeMeaning classifyCutStroke(const geometry::Stroke& stroke) {
  stroke.validate(2);
  CutStrokeMeaning m;
  m.line = stroke;
  if (auto corner = stroke.endCorner()) {
    m.deactivate = true;
    m.side = corner->side;
    m.line = geometry::Stroke(std::vector<Vec2>(stroke.points().begin(), stroke.points().begin() + std::ptrdiff_t(corner->index) + 1));
  }
  return m;
}

geometry::Camera cameraFacingCut(const geometry::Camera& camera, const geometry::Stroke& stroke, int side) {
  stroke.validate(2);
  const Vec2 a = stroke.points().front(), b = stroke.points().back();
  Vec2 d = b - a;
  if (d.norm() < 1e-9) return camera;
  d.normalize();
  // Screen left (y down) is (dy, -dx); screen x maps to the camera's right, screen y to its down.
  const Vec3 fwd = camera.forward();
  const Vec3 right = fwd.cross(camera.up).normalized();
  const Vec3 up = right.cross(fwd);
  const Vec2 leftScreen(d.y(), -d.x());
  const Vec3 leftWorld = (leftScreen.x() * right - leftScreen.y() * up).normalized() * (side >= 0 ? 1.0 : -1.0);
  const Vec3 along = (d.x() * right - d.y() * up).normalized();
  geometry::Camera c = camera;
  const double dist = (camera.eye - camera.target).norm();
  // The cut face contains the view direction and the stroke; look at it from the removed side.
  c.eye = camera.target + dist * leftWorld;
  // Keep the old up where it stays clear of the new view direction; a cut across the screen
  // (the face seen from above or below) takes the old view direction as up instead.
  const Vec3 f = c.forward();
  Vec3 u = up - up.dot(f) * f;
  if (u.norm() < 0.3) u = fwd - fwd.dot(f) * f;
  c.up = u.normalized();
  (void)along;
  return c;
}

}  // namespace cutaway::sketch
