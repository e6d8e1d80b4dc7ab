// The straightening stroke (see straighten.h): covered cells from the depth image, a coarse
// mesh over them, the vertices snapped to the stroke and their straight targets, ARAP step 1,
// the points relocated.

#include "cutaway/repeat/straighten.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "cutaway/deform/barycentric.h"
#include "cutaway/error.h"
#include "cutaway/repeat/depth_image.h"

namespace cutaway::repeat {

namespace {

using Mat2 = Eigen::Matrix2d;

Vec2 perp(const Vec2& v) { return Vec2(-v.y(), v.x()); }

void checkOptions(const StraightenOptions& o) {
  if (!(o.gridPixels >= 4 && o.gridPixels <= 400))
    throw Error(ErrorCode::InvalidArgument, "straighten: gridPixels must be in [4, 400], got " + std::to_string(o.gridPixels));
  if (o.depthPixels < 16 || o.depthPixels > 8192)
    throw Error(ErrorCode::InvalidArgument, "straighten: depthPixels must be in [16, 8192], got " + std::to_string(o.depthPixels));
}

void checkSource(const geometry::Mesh& source) {
  if (source.positions.empty()) throw Error(ErrorCode::InvalidArgument, "straighten: the source has no point");
  for (std::size_t i = 0; i < source.positions.size(); ++i)
    if (!source.positions[i].allFinite())
      throw Error(ErrorCode::InvalidArgument, "straighten: the source's point " + std::to_string(i) + " is not finite");
}

// The stroke as a polyline with its arc lengths (consecutive repeated points dropped).
struct StrokeLine {
  std::vector<Vec2> p;
  std::vector<double> s;  // arc length at each point
  double length = 0;
  Vec2 centroid{0, 0};    // arc-length weighted
};

StrokeLine strokeLine(const geometry::Stroke& stroke, double gridPixels) {
  stroke.validate(2);
  StrokeLine l;
  for (const Vec2& q : stroke.points())
    if (l.p.empty() || (q - l.p.back()).norm() > 1e-9) l.p.push_back(q);
  if (l.p.size() < 2) throw Error(ErrorCode::InvalidStroke, "straighten: the stroke has fewer than 2 distinct points");
  l.s.assign(l.p.size(), 0.0);
  Vec2 weighted(0, 0);
  for (std::size_t k = 1; k < l.p.size(); ++k) {
    const double len = (l.p[k] - l.p[k - 1]).norm();
    l.s[k] = l.s[k - 1] + len;
    weighted += len * 0.5 * (l.p[k] + l.p[k - 1]);
  }
  l.length = l.s.back();
  if (l.length < gridPixels)
    throw Error(ErrorCode::InvalidStroke, "straighten: the stroke is " + std::to_string(l.length) + " pixels long, shorter than a grid cell (" +
                                              std::to_string(gridPixels) + ")");
  l.centroid = weighted / l.length;
  return l;
}

// Step 1: vertical when the end points differ more in y than in x.
Axis strokeAxis(const StrokeLine& l) {
  const Vec2 d = l.p.back() - l.p.front();
  return std::abs(d.y()) >= std::abs(d.x()) ? Axis::Y : Axis::X;
}

// Step 2: the viewport's square cells; label -1 where nothing is seen, 0 where something is.
struct Cells {
  int cols = 0, rows = 0;
  double size = 40;
  std::vector<int> label;
  int& at(int i, int j) { return label[std::size_t(j) * std::size_t(cols) + std::size_t(i)]; }
  int at(int i, int j) const { return label[std::size_t(j) * std::size_t(cols) + std::size_t(i)]; }
};

Cells coveredCells(const geometry::Mesh& source, const geometry::Camera& camera, const StraightenOptions& o) {
  geometry::Camera c = camera;
  const double shrink = std::min(1.0, double(o.depthPixels) / std::max(camera.width, camera.height));
  c.width = std::max(1, int(std::lround(camera.width * shrink)));
  c.height = std::max(1, int(std::lround(camera.height * shrink)));
  const DepthImage image = rasterizeDepth(source, c);
  Cells cells;
  cells.size = o.gridPixels;
  cells.cols = int(std::ceil(camera.width / o.gridPixels));
  cells.rows = int(std::ceil(camera.height / o.gridPixels));
  cells.label.assign(std::size_t(cells.cols) * std::size_t(cells.rows), -1);
  const double sx = double(camera.width) / c.width, sy = double(camera.height) / c.height;
  auto cellOf = [&](double px, int n) { return std::clamp(int(std::floor(px / o.gridPixels)), 0, n - 1); };
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      if (!image.covered(x, y)) continue;
      // The camera pixels this depth pixel spans, and the cells they lie in.
      const int i0 = cellOf(x * sx, cells.cols), i1 = cellOf((x + 1) * sx - 1e-6, cells.cols);
      const int j0 = cellOf(y * sy, cells.rows), j1 = cellOf((y + 1) * sy - 1e-6, cells.rows);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) cells.at(i, j) = 0;
    }
  return cells;
}

// The covered cells' parts: cells sharing an edge (so the mesh's triangles sharing an edge)
// get one label 0, 1, ...; returns how many.
int labelParts(Cells& cells) {
  for (int& l : cells.label) l = l < 0 ? -1 : -2;  // -2: covered, not labeled yet
  int parts = 0;
  std::vector<std::pair<int, int>> stack;
  for (int j0 = 0; j0 < cells.rows; ++j0)
    for (int i0 = 0; i0 < cells.cols; ++i0) {
      if (cells.at(i0, j0) != -2) continue;
      cells.at(i0, j0) = parts;
      stack.assign(1, {i0, j0});
      while (!stack.empty()) {
        const auto [i, j] = stack.back();
        stack.pop_back();
        const int ni[4] = {i - 1, i + 1, i, i}, nj[4] = {j, j, j - 1, j + 1};
        for (int k = 0; k < 4; ++k)
          if (ni[k] >= 0 && nj[k] >= 0 && ni[k] < cells.cols && nj[k] < cells.rows && cells.at(ni[k], nj[k]) == -2) {
            cells.at(ni[k], nj[k]) = parts;
            stack.push_back({ni[k], nj[k]});
          }
      }
      ++parts;
    }
  return parts;
}

// Where a point lies along the stroke: arc length s of its closest point and signed offset d
// across it (along perp of the tangent); none when that closest point is an end of the stroke
// or farther than `radius`.
struct StrokeCoordinates {
  double s = 0, d = 0;
};

std::optional<StrokeCoordinates> strokeCoordinates(const StrokeLine& l, const Vec2& q, double radius) {
  double best = radius * radius;
  std::size_t bestK = 0;
  double bestT = -1;
  for (std::size_t k = 0; k + 1 < l.p.size(); ++k) {
    const Vec2 e = l.p[k + 1] - l.p[k];
    const double t = std::clamp((q - l.p[k]).dot(e) / e.squaredNorm(), 0.0, 1.0);
    const double d2 = (l.p[k] + t * e - q).squaredNorm();
    if (d2 <= best) best = d2, bestK = k, bestT = t;
  }
  const std::size_t last = l.p.size() - 2;
  if (bestT < 0 || (bestK == 0 && bestT <= 0) || (bestK == last && bestT >= 1)) return std::nullopt;
  const Vec2 c = l.p[bestK] + bestT * (l.p[bestK + 1] - l.p[bestK]);
  Vec2 tangent = (l.p[bestK + 1] - l.p[bestK]).normalized();
  if (bestT <= 0) tangent += (l.p[bestK] - l.p[bestK - 1]).normalized();  // at an inner polyline vertex: the mean direction
  if (bestT >= 1) tangent += (l.p[bestK + 2] - l.p[bestK + 1]).normalized();
  // A stroke that turns straight back at the vertex: the segment's own direction.
  tangent = tangent.norm() > 1e-9 ? Vec2(tangent.normalized()) : Vec2((l.p[bestK + 1] - l.p[bestK]).normalized());
  return StrokeCoordinates{l.s[bestK] + bestT * (l.s[bestK + 1] - l.s[bestK]), perp(tangent).dot(q - c)};
}

// Step 4: the straight line's direction (the stroke's sense along the axis) and a target.
Vec2 straightDirection(const StrokeLine& l, Axis axis) {
  const Vec2 d = l.p.back() - l.p.front();
  return axis == Axis::Y ? Vec2(0, d.y() >= 0 ? 1 : -1) : Vec2(d.x() >= 0 ? 1 : -1, 0);
}

Vec2 straightTarget(const StrokeLine& l, const Vec2& direction, const StrokeCoordinates& c) {
  return l.centroid + (c.s - 0.5 * l.length) * direction + c.d * perp(direction);
}

// Steps 3 and 4: the coarse mesh over the parts with at least 2 snapped vertices, and those
// vertices with their targets.
struct CoarseMesh {
  deform::Mesh2 mesh;
  std::vector<int> handles;
  std::vector<Vec2> targets;
};

CoarseMesh coarseMesh(Cells& cells, const StrokeLine& line, Axis axis) {
  const int parts = labelParts(cells);
  const int vcols = cells.cols + 1, vrows = cells.rows + 1;
  const double g = cells.size;
  auto corner = [&](int i, int j) { return Vec2(i * g, j * g); };
  // The grid vertices snapped to the stroke, and how many each part has.
  std::vector<std::optional<StrokeCoordinates>> snapped(std::size_t(vcols) * std::size_t(vrows));
  std::vector<int> perPart(std::size_t(parts), 0);
  for (int j = 0; j < vrows; ++j)
    for (int i = 0; i < vcols; ++i) {
      int seen[4], n = 0;
      for (int dj = -1; dj <= 0; ++dj)
        for (int di = -1; di <= 0; ++di) {
          const int ci = i + di, cj = j + dj;
          if (ci < 0 || cj < 0 || ci >= cells.cols || cj >= cells.rows || cells.at(ci, cj) < 0) continue;
          if (std::find(seen, seen + n, cells.at(ci, cj)) == seen + n) seen[n++] = cells.at(ci, cj);
        }
      if (n == 0) continue;
      auto c = strokeCoordinates(line, corner(i, j), 0.5 * g);
      if (!c) continue;
      snapped[std::size_t(j) * std::size_t(vcols) + std::size_t(i)] = c;
      for (int k = 0; k < n; ++k) ++perPart[std::size_t(seen[k])];
    }
  CoarseMesh out;
  const Vec2 direction = straightDirection(line, axis);
  std::vector<int> id(snapped.size(), -1);
  auto vertex = [&](int i, int j) {
    const std::size_t v = std::size_t(j) * std::size_t(vcols) + std::size_t(i);
    if (id[v] < 0) {
      id[v] = int(out.mesh.vertices.size());
      out.mesh.vertices.push_back(corner(i, j));
      if (snapped[v]) {
        out.handles.push_back(id[v]);
        out.targets.push_back(straightTarget(line, direction, *snapped[v]));
      }
    }
    return id[v];
  };
  for (int j = 0; j < cells.rows; ++j)
    for (int i = 0; i < cells.cols; ++i) {
      const int part = cells.at(i, j);
      if (part < 0 || perPart[std::size_t(part)] < 2) continue;
      const int a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1), d = vertex(i, j + 1);
      if ((i + j) % 2 == 0) {  // alternate diagonals: no preferred direction
        out.mesh.triangles.push_back({a, b, c});
        out.mesh.triangles.push_back({a, c, d});
      } else {
        out.mesh.triangles.push_back({a, b, d});
        out.mesh.triangles.push_back({b, c, d});
      }
    }
  if (out.handles.size() < 2)
    throw Error(ErrorCode::InvalidArgument, "straighten: the stroke misses the rendered object (" + std::to_string(out.handles.size()) +
                                                " mesh vertices within half a cell of it; 2 are needed)");
  return out;
}

// Step 6 for a point cloud's normals: through the inverse transpose of the triangle's linear
// map in the screen plane (exact for an orthographic camera; the view direction component kept).
void carryNormals(const geometry::Camera& camera, const deform::Mesh2& rest, const std::vector<Vec2>& deformed,
                  const std::vector<deform::ScreenPoint>& bound, std::vector<Vec3f>& normals) {
  const Vec3 forward = camera.forward();
  const Vec3 right = forward.cross(camera.up).normalized();
  const Vec3 down = -right.cross(forward);  // screen y grows downward
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const int t = bound[i].location.triangle;
    if (t < 0) continue;
    const auto& tri = rest.triangles[std::size_t(t)];
    Mat2 from, to;
    from << rest.vertices[tri[1]] - rest.vertices[tri[0]], rest.vertices[tri[2]] - rest.vertices[tri[0]];
    to << deformed[tri[1]] - deformed[tri[0]], deformed[tri[2]] - deformed[tri[0]];
    const Mat2 linear = to * from.inverse();
    const double det = linear.determinant();
    if (!(std::abs(det) > 1e-12)) continue;
    const Vec3 n = normals[i].cast<double>();
    const Vec2 across = linear.inverse().transpose() * Vec2(n.dot(right), n.dot(down));
    const Vec3 moved = across.x() * right + across.y() * down + n.dot(forward) * forward;
    if (moved.norm() > 0) normals[i] = moved.normalized().cast<float>();
  }
}

}  // namespace

StraightenResult straighten(const geometry::Mesh& source, const geometry::Camera& camera, const geometry::Stroke& stroke,
                            const StraightenOptions& options) {
  checkOptions(options);
  camera.validate();
  const StrokeLine line = strokeLine(stroke, options.gridPixels);
  checkSource(source);
  StraightenResult r;
  r.axis = strokeAxis(line);
  r.strokeLength = line.length;

  Cells cells = coveredCells(source, camera, options);
  CoarseMesh coarse = coarseMesh(cells, line, r.axis);
  r.constrainedVertices = int(coarse.handles.size());
  r.meshVertices = coarse.mesh.vertices.size();

  deform::ArapOptions arap;
  arap.scaleAdjustment = options.scaleAdjustment;
  r.deformedScreen = deform::arapDeform(coarse.mesh, coarse.handles, coarse.targets, arap);

  const deform::MeshLocator locator(coarse.mesh);
  std::vector<deform::ScreenPoint> bound;
  deform::bindToScreen(camera, locator, source.positions, bound);
  r.source = source;
  deform::deformOnScreen(camera, locator, bound, r.deformedScreen, r.source.positions);
  if (!r.source.triangles.empty()) {
    if (!r.source.normals.empty()) r.source.computeNormals();
  } else if (!r.source.normals.empty()) {
    carryNormals(camera, coarse.mesh, r.deformedScreen, bound, r.source.normals);
  }
  r.screenMesh = std::move(coarse.mesh);
  r.constrained = std::move(coarse.handles);
  r.targets = std::move(coarse.targets);
  return r;
}

}  // namespace cutaway::repeat
