// Point location in a 2D mesh and the screen-plane deformation of 3D points (barycentric.h).

#include "cutaway/deform/barycentric.h"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "cutaway/error.h"
#include "cutaway/parallel.h"

namespace cutaway::deform {

namespace {

constexpr double kInside = -1e-9;  // weights down to this count as inside

inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double segmentDistance2(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).squaredNorm();
}

std::string str(const Vec3& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

}  // namespace

Vec3 barycentric(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  const double d = cross(b - a, c - a);
  const double wa = cross(b - p, c - p) / d;
  const double wb = cross(c - p, a - p) / d;
  return Vec3(wa, wb, 1.0 - wa - wb);
}

MeshLocator::MeshLocator(const Mesh2& rest, const LocateOptions& options) : mMesh(rest), mOptions(options) {
  validateMesh(mMesh);
  Vec2 lo = mMesh.vertices[0], hi = lo;
  for (const Vec2& v : mMesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Vec2 size = (hi - lo).cwiseMax(Vec2::Constant(1e-300));
  const double cells = std::max(1.0, 0.5 * double(mMesh.triangles.size()));
  mCell = std::sqrt(size.x() * size.y() / cells);
  // A mesh much longer than wide: no cell wider than the mesh is long.
  mCell = std::max({mCell, size.x() / 2048.0, size.y() / 2048.0});
  mCell = std::min(mCell, std::max(size.x(), size.y()));
  mLo = lo;
  mCols = std::clamp(int(std::ceil(size.x() / mCell)), 1, 2048);
  mRows = std::clamp(int(std::ceil(size.y() / mCell)), 1, 2048);
  auto cellRange = [&](int t, int& c0, int& c1, int& r0, int& r1) {
    const auto& tri = mMesh.triangles[t];
    const Vec2 &a = mMesh.vertices[tri[0]], &b = mMesh.vertices[tri[1]], &c = mMesh.vertices[tri[2]];
    const Vec2 tlo = a.cwiseMin(b).cwiseMin(c), thi = a.cwiseMax(b).cwiseMax(c);
    c0 = std::clamp(int(std::floor((tlo.x() - mLo.x()) / mCell)), 0, mCols - 1);
    c1 = std::clamp(int(std::floor((thi.x() - mLo.x()) / mCell)), 0, mCols - 1);
    r0 = std::clamp(int(std::floor((tlo.y() - mLo.y()) / mCell)), 0, mRows - 1);
    r1 = std::clamp(int(std::floor((thi.y() - mLo.y()) / mCell)), 0, mRows - 1);
  };
  mCellStart.assign(std::size_t(mCols) * mRows + 1, 0);
  const int nt = int(mMesh.triangles.size());
  for (int t = 0; t < nt; ++t) {
    int c0, c1, r0, r1;
    cellRange(t, c0, c1, r0, r1);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) ++mCellStart[std::size_t(r) * mCols + c + 1];
  }
  for (std::size_t i = 1; i < mCellStart.size(); ++i) mCellStart[i] += mCellStart[i - 1];
  mCellTriangles.resize(mCellStart.back());
  std::vector<int> fill(mCellStart.begin(), mCellStart.end() - 1);
  for (int t = 0; t < nt; ++t) {
    int c0, c1, r0, r1;
    cellRange(t, c0, c1, r0, r1);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) mCellTriangles[fill[std::size_t(r) * mCols + c]++] = t;
  }
}

PointLocation MeshLocator::locate(const Vec2& p) const {
  PointLocation out;
  if (mMesh.triangles.empty() || !std::isfinite(p.x()) || !std::isfinite(p.y())) return out;
  const auto weightsOf = [&](int t) {
    const auto& tri = mMesh.triangles[t];
    return barycentric(p, mMesh.vertices[tri[0]], mMesh.vertices[tri[1]], mMesh.vertices[tri[2]]);
  };
  const int col = std::clamp(int(std::floor((p.x() - mLo.x()) / mCell)), 0, mCols - 1);
  const int row = std::clamp(int(std::floor((p.y() - mLo.y()) / mCell)), 0, mRows - 1);
  // Inside: the deepest of the cell's triangles.
  const std::size_t cell = std::size_t(row) * mCols + col;
  double best = -std::numeric_limits<double>::infinity();
  for (int k = mCellStart[cell]; k < mCellStart[cell + 1]; ++k) {
    const int t = mCellTriangles[k];
    const Vec3 w = weightsOf(t);
    const double depth = w.minCoeff();
    if (depth > best) {
      best = depth;
      out.triangle = t;
      out.weights = w;
    }
  }
  if (out.triangle >= 0 && best >= kInside) {
    out.inside = true;
    return out;
  }
  out = PointLocation{};
  if (!mOptions.extrapolate) return out;
  // Outside: the nearest triangle, ring by ring of cells until no farther cell can be nearer.
  double bestD2 = std::numeric_limits<double>::infinity();
  const int maxRing = std::max(mCols, mRows);
  for (int ring = 0; ring <= maxRing; ++ring) {
    const int r0 = row - ring, r1 = row + ring, c0 = col - ring, c1 = col + ring;
    for (int r = std::max(r0, 0); r <= std::min(r1, mRows - 1); ++r)
      for (int c = std::max(c0, 0); c <= std::min(c1, mCols - 1); ++c) {
        if (r != r0 && r != r1 && c != c0 && c != c1) continue;  // the ring only
        const std::size_t id = std::size_t(r) * mCols + c;
        for (int k = mCellStart[id]; k < mCellStart[id + 1]; ++k) {
          const int t = mCellTriangles[k];
          const auto& tri = mMesh.triangles[t];
          const Vec2 &a = mMesh.vertices[tri[0]], &b = mMesh.vertices[tri[1]], &cc = mMesh.vertices[tri[2]];
          const double d2 = std::min({segmentDistance2(p, a, b), segmentDistance2(p, b, cc), segmentDistance2(p, cc, a)});
          if (d2 < bestD2) {
            bestD2 = d2;
            out.triangle = t;
          }
        }
      }
    // Cells beyond this ring lie at least `ring` cells away from the point's (clamped) cell.
    const double reach = ring * mCell;
    if (out.triangle >= 0 && bestD2 <= reach * reach) break;
  }
  if (out.triangle >= 0) out.weights = weightsOf(out.triangle);
  return out;
}

PointLocation MeshLocator::locate(const Vec2& p, int hint) const {
  if (hint >= 0 && hint < int(mMesh.triangles.size()) && std::isfinite(p.x()) && std::isfinite(p.y())) {
    const auto& tri = mMesh.triangles[std::size_t(hint)];
    const Vec3 w = barycentric(p, mMesh.vertices[tri[0]], mMesh.vertices[tri[1]], mMesh.vertices[tri[2]]);
    if (w.minCoeff() > 1e-9) return PointLocation{hint, w, true};
  }
  return locate(p);
}

void MeshLocator::locate(std::span<const Vec2> points, std::vector<PointLocation>& out) const {
  out.resize(points.size());
  parallelFor(points.size(), [&](std::size_t i) { out[i] = locate(points[i]); }, 256);
}

Vec2 MeshLocator::map(const PointLocation& location, const Vec2& rest, std::span<const Vec2> deformed) const {
  if (location.triangle < 0) return rest;
  assert(deformed.size() == mMesh.vertices.size());
  const auto& tri = mMesh.triangles[location.triangle];
  const Vec3& w = location.weights;
  return w.x() * deformed[tri[0]] + w.y() * deformed[tri[1]] + w.z() * deformed[tri[2]];
}

void bindToScreen(const geometry::Camera& camera, const MeshLocator& locator, std::span<const Vec3> points, std::vector<ScreenPoint>& out) {
  const geometry::CameraProjector screen(camera);
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite()) throw Error(ErrorCode::InvalidArgument, "deform: point " + std::to_string(i) + " is not finite: " + str(points[i]));
  out.resize(points.size());
  std::atomic<std::size_t> behind{points.size()};
  parallelFor(points.size(), [&](std::size_t i) {
    double w = 0;
    out[i].screen = screen.project(points[i], &w);
    if (!(w > 0)) {
      std::size_t expected = behind.load();
      while (i < expected && !behind.compare_exchange_weak(expected, i)) {
      }
      out[i].location = PointLocation{};
      return;
    }
    out[i].location = locator.locate(out[i].screen.head<2>());
  }, 256);
  if (behind.load() < points.size()) {
    const std::size_t i = behind.load();
    throw Error(ErrorCode::InvalidArgument, "deform: point " + std::to_string(i) + " " + str(points[i]) + " is not in front of the camera");
  }
}

void deformOnScreen(const geometry::Camera& camera, const MeshLocator& locator, std::span<const ScreenPoint> bound, std::span<const Vec2> deformed,
                    std::vector<Vec3>& out) {
  if (deformed.size() != locator.mesh().vertices.size())
    throw Error(ErrorCode::InvalidArgument, "deform: " + std::to_string(deformed.size()) + " deformed vertices for a mesh of " +
                                                std::to_string(locator.mesh().vertices.size()));
  const geometry::CameraProjector screen(camera);
  out.resize(bound.size());
  parallelFor(bound.size(), [&](std::size_t i) {
    const ScreenPoint& b = bound[i];
    const Vec2 moved = locator.map(b.location, b.screen.head<2>(), deformed);
    out[i] = screen.unproject(Vec3(moved.x(), moved.y(), b.screen.z()));
  }, 1024);
}

std::vector<Vec3> deformPointsOnScreen(const geometry::Camera& camera, const MeshLocator& locator, std::span<const Vec3> points,
                                       std::span<const Vec2> deformed) {
  std::vector<ScreenPoint> bound;
  bindToScreen(camera, locator, points, bound);
  std::vector<Vec3> out;
  deformOnScreen(camera, locator, bound, deformed, out);
  return out;
}

}  // namespace cutaway::deform
