// Poisson surface reconstruction of a point cloud with normals (see reconstruct.h): CGAL's,
// not our own (it is packaged in Debian's libcgal-dev with the Eigen solver it needs).

#define CGAL_EIGEN3_ENABLED 1
#include "cutaway/repeat/reconstruct.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/poisson_surface_reconstruction.h>
#include <CGAL/property_map.h>
#include <CGAL/Random.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>
#include <map>
#include <numeric>
#include <utility>
#include <vector>

#include "cutaway/error.h"

namespace cutaway::repeat {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using PointWithNormal = std::pair<Point, Vector>;
using Polyhedron = CGAL::Polyhedron_3<Kernel>;

// Step: the cloud checked and as CGAL's points with normals.
std::vector<PointWithNormal> orientedPoints(const geometry::Mesh& cloud) {
  if (!cloud.triangles.empty())
    throw Error(ErrorCode::InvalidArgument, "Poisson reconstruction takes a point cloud, got a mesh with " + std::to_string(cloud.triangles.size()) + " triangles");
  if (cloud.positions.size() < 10)
    throw Error(ErrorCode::InvalidArgument, "Poisson reconstruction needs at least 10 points, got " + std::to_string(cloud.positions.size()));
  if (cloud.normals.size() != cloud.positions.size())
    throw Error(ErrorCode::InvalidArgument, "Poisson reconstruction needs one normal per point: the cloud has " + std::to_string(cloud.positions.size()) +
                                                " points and " + std::to_string(cloud.normals.size()) + " normals");
  std::vector<PointWithNormal> out;
  out.reserve(cloud.positions.size());
  for (std::size_t i = 0; i < cloud.positions.size(); ++i) {
    const Vec3& p = cloud.positions[i];
    const Vec3 n = cloud.normals[i].cast<double>();
    if (!p.allFinite() || !n.allFinite() || !(n.norm() > 1e-12))
      throw Error(ErrorCode::InvalidArgument, "point " + std::to_string(i) + " of the cloud has a non-finite position or a zero or non-finite normal");
    const Vec3 u = n.normalized();
    out.emplace_back(Point(p.x(), p.y(), p.z()), Vector(u.x(), u.y(), u.z()));
  }
  return out;
}

// Step: the closed polyhedron as an indexed mesh (its facets are triangles).
geometry::Mesh indexedMesh(const Polyhedron& surface) {
  geometry::Mesh out;
  std::map<Polyhedron::Vertex_const_handle, unsigned> index;
  for (auto v = surface.vertices_begin(); v != surface.vertices_end(); ++v) {
    index[v] = unsigned(out.positions.size());
    out.positions.emplace_back(v->point().x(), v->point().y(), v->point().z());
  }
  for (auto f = surface.facets_begin(); f != surface.facets_end(); ++f) {
    std::vector<unsigned> corners;
    auto h = f->facet_begin();
    do corners.push_back(index.at(h->vertex()));
    while (++h != f->facet_begin());
    for (std::size_t k = 1; k + 1 < corners.size(); ++k) out.triangles.push_back({corners[0], corners[k], corners[k + 1]});
  }
  return out;
}

// Step: the points in clusters, a cluster being points joined by steps of at most `reach`
// (CGAL's surface mesher starts from seeds and can miss a separate component: a pasted row of
// separate elements is reconstructed cluster by cluster).
// The points bucketed in cubes of side `cell`.
struct PointGrid {
  using Key = std::array<long long, 3>;
  double cell = 1;
  std::map<Key, std::vector<std::size_t>> cells;
  PointGrid(const std::vector<PointWithNormal>& points, double side) : cell(side) {
    for (std::size_t i = 0; i < points.size(); ++i) cells[keyOf(points[i].first.x(), points[i].first.y(), points[i].first.z())].push_back(i);
  }
  Key keyOf(double x, double y, double z) const {
    return {(long long)std::floor(x / cell), (long long)std::floor(y / cell), (long long)std::floor(z / cell)};
  }
};

std::vector<std::vector<std::size_t>> clusters(const std::vector<PointWithNormal>& points, double reach) {
  std::vector<std::size_t> parent(points.size());
  std::iota(parent.begin(), parent.end(), std::size_t(0));
  auto find = [&](std::size_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  const PointGrid grid(points, reach);
  const double reach2 = reach * reach;
  for (const auto& [cell, members] : grid.cells)
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto other = grid.cells.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
          if (other == grid.cells.end() || other->first < cell) continue;  // each pair of cells once
          const bool same = other->first == cell;
          for (std::size_t a : members)
            for (std::size_t b : other->second)
              if ((!same || a < b) && CGAL::squared_distance(points[a].first, points[b].first) <= reach2) parent[find(a)] = find(b);
        }
  std::map<std::size_t, std::vector<std::size_t>> byRoot;
  for (std::size_t i = 0; i < points.size(); ++i) byRoot[find(i)].push_back(i);
  std::vector<std::vector<std::size_t>> out;
  for (auto& [root, members] : byRoot) out.push_back(std::move(members));
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.front() < b.front(); });
  return out;
}

// Step: one cluster's surface (its polyhedron's facets, as triangles, appended to `out`).
bool reconstructCluster(const std::vector<PointWithNormal>& points, double spacing, const ReconstructOptions& o, geometry::Mesh& out) {
  Polyhedron surface;
  // The surface mesher draws its first points from CGAL's default random generator: seeded here.
  CGAL::get_default_random() = CGAL::Random(1);
  if (!CGAL::poisson_surface_reconstruction_delaunay(points.begin(), points.end(), CGAL::First_of_pair_property_map<PointWithNormal>(),
                                                     CGAL::Second_of_pair_property_map<PointWithNormal>(), surface, spacing, o.angle, o.radius,
                                                     o.distance) ||
      surface.size_of_facets() == 0)
    return false;
  const geometry::Mesh part = indexedMesh(surface);
  const unsigned base = unsigned(out.positions.size());
  out.positions.insert(out.positions.end(), part.positions.begin(), part.positions.end());
  for (const auto& t : part.triangles) out.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return true;
}

// Step: vertices in lexicographic order, each triangle from its least vertex, triangles
// sorted: CGAL's output order follows memory addresses, this one the surface alone.
void canonicalOrder(geometry::Mesh& mesh) {
  std::vector<int> order(mesh.positions.size());
  std::iota(order.begin(), order.end(), 0);
  auto key = [&](int v) { const Vec3& p = mesh.positions[std::size_t(v)]; return std::make_tuple(p.x(), p.y(), p.z()); };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  std::vector<int> newIndex(order.size());
  std::vector<Vec3> positions(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    newIndex[std::size_t(order[i])] = int(i);
    positions[i] = mesh.positions[std::size_t(order[i])];
  }
  mesh.positions = std::move(positions);
  for (auto& t : mesh.triangles) {
    for (auto& v : t) v = decltype(v + 0)(newIndex[std::size_t(v)]);
    while (t[0] > t[1] || t[0] > t[2]) std::rotate(t.begin(), t.begin() + 1, t.end());
  }
  std::sort(mesh.triangles.begin(), mesh.triangles.end());
}

// Step: each closed component turned to face where the input normals point (the mesher
// orients every component consistently, but not every one outward; a cavity's shell faces in):
// its vertex normals against the nearest input point's normal, summed.
void orientByNormals(geometry::Mesh& mesh, const std::vector<PointWithNormal>& points, double spacing) {
  std::vector<int> parent(mesh.positions.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[std::size_t(v)] != v) v = parent[std::size_t(v)] = parent[std::size_t(parent[std::size_t(v)])];
    return v;
  };
  for (const auto& t : mesh.triangles)
    for (int k = 1; k < 3; ++k) parent[std::size_t(find(int(t[k])))] = find(int(t[0]));
  mesh.computeNormals();
  const PointGrid grid(points, 4 * spacing);
  std::map<int, double> agreement;  // per component
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3& x = mesh.positions[v];
    const PointGrid::Key c = grid.keyOf(x.x(), x.y(), x.z());
    double best = 1e300;
    Vec3 normal = Vec3::Zero();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto cell = grid.cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (cell == grid.cells.end()) continue;
          for (std::size_t i : cell->second) {
            const Point& p = points[i].first;
            const double d = (Vec3(p.x(), p.y(), p.z()) - x).squaredNorm();
            if (d < best) best = d, normal = Vec3(points[i].second.x(), points[i].second.y(), points[i].second.z());
          }
        }
    agreement[find(int(v))] += normal.dot(mesh.normals[v].cast<double>());
  }
  for (auto& t : mesh.triangles)
    if (agreement[find(int(t[0]))] < 0) std::swap(t[1], t[2]);
}

}  // namespace

geometry::Mesh reconstructSurface(const geometry::Mesh& cloud, const ReconstructOptions& options, ReconstructReport* report) {
  if (!(options.spacing >= 0) || !std::isfinite(options.spacing) || !(options.angle > 0 && options.angle < 90) || !(options.radius > 0) ||
      !(options.distance > 0))
    throw Error(ErrorCode::InvalidArgument, "Poisson options out of range: spacing >= 0, angle in (0, 90) degrees, radius and distance > 0");
  const std::vector<PointWithNormal> points = orientedPoints(cloud);
  reportProgress(options.progress, 0.0, "reconstructing the surface");
  double spacing = options.spacing;
  if (spacing == 0)
    spacing = CGAL::compute_average_spacing<CGAL::Sequential_tag>(points, 6, CGAL::parameters::point_map(CGAL::First_of_pair_property_map<PointWithNormal>()));
  if (!(spacing > 0)) throw Error(ErrorCode::InvalidArgument, "the cloud's points all coincide: no spacing to reconstruct at");
  geometry::Mesh out;
  std::size_t missed = 0;
  const auto groups = clusters(points, 4 * spacing);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    reportProgress(options.progress, double(g) / double(groups.size()), "reconstructing the surface");
    if (groups[g].size() < 10) {  // a few stray points: no surface of their own
      ++missed;
      continue;
    }
    std::vector<PointWithNormal> members;
    for (std::size_t i : groups[g]) members.push_back(points[i]);
    if (!reconstructCluster(members, spacing, options, out)) ++missed;
  }
  if (out.triangles.empty())
    throw Error(ErrorCode::InvalidArgument, "Poisson reconstruction found no surface through the " + std::to_string(points.size()) +
                                                " points (spacing " + std::to_string(spacing) + "): are the normals consistent?");
  canonicalOrder(out);
  orientByNormals(out, points, spacing);
  out.computeNormals();
  reportProgress(options.progress, 1.0, "surface reconstructed");
  if (report) *report = ReconstructReport{spacing, points.size(), out.triangles.size(), groups.size(), missed};
  return out;
}

bool poissonAvailable() { return true; }

}  // namespace cutaway::repeat
