#include "cutaway/sketch/inflate.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <string>

#include "cutaway/error.h"
#include "cutaway/geometry/bilinear.h"
#include "cutaway/geometry/mesh.h"
#include "cutaway/geometry/planar.h"

namespace cutaway::sketch {

double HeightField::at(const Vec2& px) const { return geometry::sampleBilinear(mHeight, mNx, mNy, mOrigin, mCell, px, 0.0); }

double HeightField::distance(const Vec2& px) const { return geometry::sampleBilinear(mDistance, mNx, mNy, mOrigin, mCell, px, mBand); }

double HeightField::maxHeight() const { return mHeight.empty() ? 0.0 : *std::max_element(mHeight.begin(), mHeight.end()); }

namespace {

bool segmentsCross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto orient = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    const double v = (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x();
    return (v > 0) - (v < 0);
  };
  return orient(a, b, c) * orient(a, b, d) < 0 && orient(c, d, a) * orient(c, d, b) < 0;
}

}  // namespace

HeightField inflate(const std::vector<geometry::Stroke>& input, const InflateOptions& options, const ProgressFn& progress) {
  if (input.empty()) throw Error(ErrorCode::InvalidStroke, "inflate needs at least one closed contour");
  if (!(options.thickness > 0 && options.thickness <= 10))
    throw Error(ErrorCode::InvalidArgument, "thickness must be in (0, 10], got " + std::to_string(options.thickness));
  if (options.maxCells < 16 || options.maxCells > 1024)
    throw Error(ErrorCode::InvalidArgument, "maxCells must be in [16, 1024], got " + std::to_string(options.maxCells));
  std::vector<geometry::Stroke> contours;
  geometry::Box3 box;
  for (std::size_t c = 0; c < input.size(); ++c) {
    const std::string name = "contour " + std::to_string(c + 1);
    try {
      input[c].validate(3);
    } catch (const Error& e) {
      throw Error(ErrorCode::InvalidStroke, name + ": " + e.what());
    }
    // A loop drawn past its start is taken as the loop; one that crosses itself elsewhere is refused.
    const geometry::ClosedLoop closed = geometry::closeLoop(input[c]);
    if (closed.crossing) geometry::throwSelfCrossing(name, *closed.crossing);
    // Resample for an even outline, then test the outline as a closed polygon.
    geometry::Stroke s = closed.loop;
    const double len = s.length();
    s = s.resampled(std::max(len / 400.0, 1.0));
    if (s.size() < 3) throw Error(ErrorCode::InvalidStroke, name + " is too short to enclose an area");
    geometry::requireNoSelfCrossing(s, name);
    if (std::abs(s.signedArea()) < 4.0) throw Error(ErrorCode::InvalidStroke, name + " encloses no area");
    for (const auto& p : s.points()) box.extend(Vec3(p.x(), p.y(), 0));
    contours.push_back(std::move(s));
  }
  for (std::size_t a = 0; a < contours.size(); ++a)
    for (std::size_t b = a + 1; b < contours.size(); ++b) {
      const auto &pa = contours[a].points(), &pb = contours[b].points();
      for (std::size_t i = 0; i < pa.size(); ++i)
        for (std::size_t j = 0; j < pb.size(); ++j)
          if (segmentsCross(pa[i], pa[(i + 1) % pa.size()], pb[j], pb[(j + 1) % pb.size()]))
            throw Error(ErrorCode::InvalidStroke, "contours " + std::to_string(a + 1) + " and " + std::to_string(b + 1) + " cross each other near " + pixelText({pa[i].x(), pa[i].y()}),
                        {pa[i].x(), pa[i].y()});
    }
  const double extent = std::max(box.size().x(), box.size().y());
  const double cell = options.cellPx > 0 ? options.cellPx : std::max(extent / options.maxCells, 0.25);
  // A margin of cells around the contours holds the outside distance band.
  const int bandCells = 6, margin = bandCells + 2;
  const Vec2 origin(box.lo.x() - margin * cell, box.lo.y() - margin * cell);
  const int nx = int(std::ceil(box.size().x() / cell)) + 2 * margin + 1, ny = int(std::ceil(box.size().y() / cell)) + 2 * margin + 1;
  if (std::size_t(nx) * std::size_t(ny) > 4'000'000u) throw Error(ErrorCode::InvalidArgument, "inflate: solve grid too large; raise cellPx");

  // Inside by the even-odd rule, one scanline per grid row. Each span between a pair of sorted
  // crossings is filled closed at both ends, rounded to nodes by index: geometry::insideEvenOdd
  // per node (half-open, compared in x) moves a few boundary nodes, and owada2003-cut's digest.
  std::vector<char> inside(std::size_t(nx) * std::size_t(ny), 0);
  std::vector<double> xs;
  for (int j = 0; j < ny; ++j) {
    const double y = origin.y() + j * cell;
    xs.clear();
    for (const auto& s : contours) geometry::appendCrossings(s.points(), y, xs);
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const int i0 = std::max(0, int(std::ceil((xs[k] - origin.x()) / cell)));
      const int i1 = std::min(nx - 1, int(std::floor((xs[k + 1] - origin.x()) / cell)));
      for (int i = i0; i <= i1; ++i) inside[std::size_t(j) * std::size_t(nx) + std::size_t(i)] = 1;
    }
  }
  std::vector<int> index(inside.size(), -1);
  int unknowns = 0;
  for (std::size_t k = 0; k < inside.size(); ++k)
    if (inside[k]) index[k] = unknowns++;
  if (unknowns == 0) throw Error(ErrorCode::InvalidStroke, "the contours enclose no area at this resolution");
  reportProgress(progress, 0.2, "inflate");

  // -Laplace(u) = 4 on the cells inside, u = 0 outside: a symmetric positive definite system.
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(std::size_t(unknowns) * 5);
  Eigen::VectorXd rhs = Eigen::VectorXd::Constant(unknowns, 4.0 * cell * cell);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int r = index[std::size_t(j) * std::size_t(nx) + std::size_t(i)];
      if (r < 0) continue;
      triplets.emplace_back(r, r, 4.0);
      const int nb[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= nx || q[1] >= ny) continue;
        const int c = index[std::size_t(q[1]) * std::size_t(nx) + std::size_t(q[0])];
        if (c >= 0) triplets.emplace_back(r, c, -1.0);
      }
    }
  Eigen::SparseMatrix<double> a(unknowns, unknowns);
  a.setFromTriplets(triplets.begin(), triplets.end());
  // A sparse direct factorization: on these 2D grids it beats (preconditioned) CG several times over.
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(a);
  if (solver.info() != Eigen::Success) throw Error(ErrorCode::Internal, "inflate: the Poisson system could not be factorized");
  Eigen::VectorXd u = solver.solve(rhs);
  reportProgress(progress, 0.9, "inflate");

  std::vector<double> h(inside.size(), 0.0);
  for (std::size_t k = 0; k < inside.size(); ++k)
    if (index[k] >= 0) h[k] = options.thickness * std::sqrt(std::max(u[index[k]], 0.0));
  // Signed distance to the contours: exact within a band of cells around them, clamped beyond.
  const double band = bandCells * cell;
  std::vector<double> dist(inside.size(), band);
  for (const auto& s : contours) {
    const auto& p = s.points();
    for (std::size_t k = 0; k < p.size(); ++k) {
      const Vec2 &a = p[k], &b = p[(k + 1) % p.size()];
      const Vec2 lo = a.cwiseMin(b) - Vec2::Constant(band), hi = a.cwiseMax(b) + Vec2::Constant(band);
      const int i0 = std::max(0, int(std::floor((lo.x() - origin.x()) / cell))), i1 = std::min(nx - 1, int(std::ceil((hi.x() - origin.x()) / cell)));
      const int j0 = std::max(0, int(std::floor((lo.y() - origin.y()) / cell))), j1 = std::min(ny - 1, int(std::ceil((hi.y() - origin.y()) / cell)));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const Vec2 q(origin.x() + i * cell, origin.y() + j * cell);
          double& d = dist[std::size_t(j) * std::size_t(nx) + std::size_t(i)];
          d = std::min(d, geometry::nearestOnSegment(q, a, b).distance);
        }
    }
  }
  for (std::size_t k = 0; k < inside.size(); ++k)
    if (inside[k]) dist[k] = -dist[k];
  HeightField field(origin, cell, nx, ny, std::move(h), std::move(dist));
  field.mBand = band;
  return field;
}

}  // namespace cutaway::sketch
