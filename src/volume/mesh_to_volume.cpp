// meshToVolume as named steps: lay out the grid, exact distances in the band, winding numbers
// along each axis, then the signed, clamped volume.

#include "cutaway/volume/mesh_to_volume.h"

#include <algorithm>
#include <cmath>

#include "cutaway/error.h"
#include "cutaway/geometry/closest_point.h"
#include "cutaway/memory.h"
#include "cutaway/parallel.h"
#include "cutaway/volume/dense_field.h"
#include "cutaway/volume/distance_transform.h"

namespace cutaway::volume {

namespace {

using geometry::Mesh;

// Step 1: the grid around the mesh's box with `padding` voxels on each side.
DenseField layoutGrid(const Mesh& mesh, const VoxelizeOptions& o) {
  const geometry::Box3 box = mesh.bounds();
  const Vec3 extent = box.hi - box.lo;
  const double longest = extent.maxCoeff();
  if (!(longest > 0)) throw Error(ErrorCode::InvalidArgument, "the mesh is flat or a single point (its box has no extent); it encloses no volume");
  const int inner = o.resolution - 1 - 2 * o.padding;
  if (inner < 4) throw Error(ErrorCode::InvalidArgument, "resolution " + std::to_string(o.resolution) + " leaves no room inside padding " + std::to_string(o.padding));
  DenseField f;
  f.transform.voxelSize = longest / inner;
  f.transform.origin = box.lo - Vec3::Constant(o.padding * f.transform.voxelSize);
  for (int a = 0; a < 3; ++a) f.dims[a] = std::min(kMaxGridResolution, int(std::ceil(extent[a] / f.transform.voxelSize - 1e-9)) + 1 + 2 * o.padding);
  return f;
}

// Step 2: distance (world units) to the nearest triangle for voxels within `band` voxels of
// one (kNoFeature elsewhere). Triangles are bucketed by slabs of z slices, one task per slab.
void bandDistances(const Mesh& mesh, double band, DenseField& f) {
  resizePrefaulted(f.values, std::size_t(f.dims.prod()));
  std::fill(f.values.begin(), f.values.end(), kNoFeature);
  constexpr int kSlab = 4;
  const int slabs = (f.dims.z() + kSlab - 1) / kSlab;
  std::vector<std::vector<std::uint32_t>> bySlab{std::size_t(slabs)};
  std::vector<std::pair<Index3, Index3>> boxes(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (int c = 0; c < 3; ++c) {
      const Vec3 v = f.transform.toVoxel(mesh.positions[mesh.triangles[t][c]]);
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const Index3 l = (lo.array() - band).ceil().cast<int>().max(0), h = (hi.array() + band).floor().cast<int>().min(f.dims.array() - 1);
    boxes[t] = {l, h};
    if ((l.array() > h.array()).any()) continue;
    for (int s = l.z() / kSlab; s <= h.z() / kSlab; ++s) bySlab[std::size_t(s)].push_back(std::uint32_t(t));
  }
  const double limit = band * f.transform.voxelSize;
  parallelFor(std::size_t(slabs), [&](std::size_t s) {
    const int z0 = int(s) * kSlab, z1 = std::min(z0 + kSlab, f.dims.z()) - 1;
    for (std::uint32_t t : bySlab[s]) {
      const auto& tri = mesh.triangles[t];
      const Vec3 &a = mesh.positions[tri[0]], &b = mesh.positions[tri[1]], &c = mesh.positions[tri[2]];
      const auto& [l, h] = boxes[t];
      for (int k = std::max(l.z(), z0); k <= std::min(h.z(), z1); ++k)
        for (int j = l.y(); j <= h.y(); ++j)
          for (int i = l.x(); i <= h.x(); ++i) {
            const Vec3 x = f.transform.toWorld(Vec3(i, j, k));
            const double d = (geometry::closestPointOnTriangle(x, a, b, c) - x).norm();
            float& out = f.values[f.index(i, j, k)];
            if (d <= limit && d < out) out = float(d);
          }
    }
  });
}

// Whether the column center p lies in the 2D triangle (a, b, c) of positive area, with a
// half-open rule on its edges so that a center on an edge shared by two triangles counts once.
bool coversCenter(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& p) {
  auto edge = [&](const Vec2& s, const Vec2& e) {
    const double w = (e.x() - s.x()) * (p.y() - s.y()) - (e.y() - s.y()) * (p.x() - s.x());
    if (w != 0) return w > 0;
    const Vec2 d = e - s;  // on the edge line: the "top-left" edges own it
    return d.y() < 0 || (d.y() == 0 && d.x() > 0);
  };
  return edge(a, b) && edge(b, c) && edge(c, a);
}

struct Crossing {
  float depth;  ///< voxel coordinate along the axis
  int sign;     ///< +1 entering (normal against the axis), -1 leaving
};

// Step 3: for one axis, adds 1 to votes[v] for each of the two rays parallel to that axis (from
// either end of the voxel's column) along which the voxel's winding number is non-zero. Crossings are gathered per column (counted, then filled),
// then each column is swept in order.
void axisVotes(const Mesh& mesh, const DenseField& f, int axis, std::vector<std::uint8_t>& votes) {
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const int nu = f.dims[u], nv = f.dims[v], na = f.dims[axis];
  const std::size_t columns = std::size_t(nu) * nv;
  std::vector<std::uint32_t> start(columns + 1, 0);
  std::vector<Crossing> crossings;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> fill;
    if (pass == 1) {
      for (std::size_t c = 0; c < columns; ++c) start[c + 1] += start[c];
      crossings.resize(start[columns]);
      fill.assign(start.begin(), start.end() - 1);
    }
    for (const auto& tri : mesh.triangles) {
      Vec3 p[3];
      for (int c = 0; c < 3; ++c) p[c] = f.transform.toVoxel(mesh.positions[tri[c]]);
      Vec2 q[3] = {{p[0][u], p[0][v]}, {p[1][u], p[1][v]}, {p[2][u], p[2][v]}};
      const double area = (q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x();
      if (area == 0 || !std::isfinite(area)) continue;
      const int sign = area < 0 ? 1 : -1;  // the normal's axis component has area's sign
      if (area < 0) {
        std::swap(q[1], q[2]);
        std::swap(p[1], p[2]);
      }
      const double ad = std::abs(area);
      const int u0 = std::max(0, int(std::ceil(std::min({q[0].x(), q[1].x(), q[2].x()})))), u1 = std::min(nu - 1, int(std::floor(std::max({q[0].x(), q[1].x(), q[2].x()}))));
      const int v0 = std::max(0, int(std::ceil(std::min({q[0].y(), q[1].y(), q[2].y()})))), v1 = std::min(nv - 1, int(std::floor(std::max({q[0].y(), q[1].y(), q[2].y()}))));
      for (int jv = v0; jv <= v1; ++jv)
        for (int iu = u0; iu <= u1; ++iu) {
          const Vec2 c(iu, jv);
          if (!coversCenter(q[0], q[1], q[2], c)) continue;
          const std::size_t col = std::size_t(iu) + std::size_t(nu) * jv;
          if (pass == 0) {
            ++start[col + 1];
            continue;
          }
          // Barycentric depth of the crossing.
          auto cross = [](const Vec2& s, const Vec2& e, const Vec2& x) { return (e.x() - s.x()) * (x.y() - s.y()) - (e.y() - s.y()) * (x.x() - s.x()); };
          const double w0 = cross(q[1], q[2], c) / ad, w1 = cross(q[2], q[0], c) / ad, w2 = 1 - w0 - w1;
          crossings[fill[col]++] = Crossing{float(w0 * p[0][axis] + w1 * p[1][axis] + w2 * p[2][axis]), sign};
        }
    }
  }
  std::array<std::size_t, 3> stride{1, std::size_t(f.dims.x()), std::size_t(f.dims.x()) * f.dims.y()};
  parallelFor(columns, [&](std::size_t col) {
    auto* b = crossings.data() + start[col];
    auto* e = crossings.data() + start[col + 1];
    if (b == e) return;
    std::sort(b, e, [](const Crossing& x, const Crossing& y) { return x.depth < y.depth; });
    const std::size_t iu = col % nu, jv = col / nu;
    const std::size_t base = iu * stride[std::size_t(u)] + jv * stride[std::size_t(v)];
    // From the far end the winding number is the one from the near end minus the column's
    // total (0 for a closed mesh; a hole the column passes misses one crossing).
    int total = 0;
    for (auto* c = b; c != e; ++c) total += c->sign;
    int winding = 0;
    for (int k = 0; k < na; ++k) {
      while (b != e && b->depth < float(k)) winding += (b++)->sign;
      votes[base + std::size_t(k) * stride[std::size_t(axis)]] += std::uint8_t((winding != 0) + (winding - total != 0));
    }
  }, 64);
}

}  // namespace

ScalarGrid meshToVolume(const Mesh& mesh, const VoxelizeOptions& o, VoxelizeReport* report, const ProgressFn& progress) {
  if (mesh.empty()) throw Error(ErrorCode::InvalidArgument, "the mesh has no triangles to voxelize");
  mesh.validate();
  if (o.resolution < 16 || o.resolution > kMaxGridResolution)
    throw Error(ErrorCode::InvalidArgument, "resolution must be in [16, " + std::to_string(kMaxGridResolution) + "], got " + std::to_string(o.resolution));
  if (o.padding < 1) throw Error(ErrorCode::InvalidArgument, "padding must be at least 1 voxel, got " + std::to_string(o.padding));
  if (!(o.band >= 1) || !std::isfinite(o.band)) throw Error(ErrorCode::InvalidArgument, "band must be at least 1 voxel, got " + std::to_string(o.band));
  DenseField f = layoutGrid(mesh, o);
  reportProgress(progress, 0.0, "distances");
  bandDistances(mesh, o.band, f);
  std::vector<std::uint8_t> votes(f.values.size(), 0);
  for (int axis = 0; axis < 3; ++axis) {
    reportProgress(progress, 0.4 + 0.15 * axis, "winding numbers");
    axisVotes(mesh, f, axis, votes);
  }
  reportProgress(progress, 0.9, "volume");
  const float band = float(o.band * f.transform.voxelSize);
  std::size_t inside = 0, disagree = 0;
  for (std::size_t n = 0; n < f.values.size(); ++n) {
    const bool in = votes[n] >= 4;  // a majority of the six rays
    inside += in;
    disagree += votes[n] > 0 && votes[n] < 6;
    // A voxel center on a face (distance 0) would put marching-cubes vertices of several edges
    // at one point (a pinch); it sits a hair off the surface on its side instead.
    const float d = std::max(std::min(f.values[n], band), float(1e-6 * f.transform.voxelSize));
    f.values[n] = in ? -d : d;
  }
  if (inside == 0) throw Error(ErrorCode::InvalidArgument, "the mesh encloses no voxel at resolution " + std::to_string(o.resolution) + " (is it open, flat or tiny?)");
  if (report) *report = VoxelizeReport{inside, disagree};
  return fromDense(f, band);
}

}  // namespace cutaway::volume
