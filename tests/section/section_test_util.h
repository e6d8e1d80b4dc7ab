#pragma once
// Shared set-up of the section tests: solids voxelized from meshes made in code, strokes in
// section coordinates, and the division operation as a Document would hold it.

#include <cmath>
#include <string>
#include <vector>

#include "cutaway/geometry/mesh.h"
#include "cutaway/geometry/primitives.h"
#include "cutaway/model/operation.h"
#include "fixtures/operation_fixtures.h"

namespace cutaway::fixtures {

inline model::Operation sectionOp(const std::string& type, nlohmann::json params) { return op(type, std::move(params)); }

/// `mesh` as region `name` of `model`, voxelized at `resolution`.
inline void addSolid(model::Model& model, const std::string& name, const geometry::Mesh& mesh, int resolution) {
  model::Region r;
  r.name = name;
  r.surface = std::make_shared<const geometry::Mesh>(mesh);
  model.add(std::move(r));
  model::applyOperation(model, sectionOp("voxelize_region", {{"region", name}, {"resolution", resolution}}));
}

/// Applies a divide with the section plane `plane` ([a, b, c, d]) and `points` in its frame,
/// plus `extra` parameters; returns the operation's report.
inline nlohmann::json divideIn(model::Model& model, nlohmann::json plane, nlohmann::json points, nlohmann::json extra = nlohmann::json::object()) {
  nlohmann::json params = std::move(extra);
  params["plane"] = std::move(plane);
  params["plane_points"] = std::move(points);
  nlohmann::json report;
  model::OperationContext ctx;
  ctx.report = &report;
  model::applyOperation(model, sectionOp("divide", params), ctx);
  return report;
}

/// A circle of `n` points in section coordinates.
inline nlohmann::json circle(const Vec2& c, double r, int n = 48) {
  nlohmann::json pts = nlohmann::json::array();
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    pts.push_back({c.x() + r * std::cos(a), c.y() + r * std::sin(a)});
  }
  return pts;
}

/// A straight line of `n` points from a to b in section coordinates.
inline nlohmann::json line(const Vec2& a, const Vec2& b, int n = 20) {
  nlohmann::json pts = nlohmann::json::array();
  for (int i = 0; i < n; ++i) {
    const Vec2 p = a + (b - a) * (double(i) / (n - 1));
    pts.push_back({p.x(), p.y()});
  }
  return pts;
}

/// A closed cone along y: base of radius `radius` at y = -h/2, apex at y = +h/2.
inline geometry::Mesh makeCone(double radius, double height, int segments = 64) {
  geometry::Mesh m;
  const double h = 0.5 * height;
  m.positions.push_back(Vec3(0, h, 0));
  m.positions.push_back(Vec3(0, -h, 0));
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * M_PI * i / segments;
    m.positions.push_back(Vec3(radius * std::sin(a), -h, radius * std::cos(a)));
  }
  for (int i = 0; i < segments; ++i) {
    const std::uint32_t a = std::uint32_t(2 + i), b = std::uint32_t(2 + (i + 1) % segments);
    m.triangles.push_back({0, a, b});
    m.triangles.push_back({1, b, a});
  }
  return m;
}

/// Positions shared bit for bit by two meshes.
inline std::size_t sharedVertices(const geometry::Mesh& a, const geometry::Mesh& b) {
  std::vector<Vec3> pa = a.positions, pb = b.positions;
  auto less = [](const Vec3& x, const Vec3& y) { return std::tie(x.x(), x.y(), x.z()) < std::tie(y.x(), y.y(), y.z()); };
  std::sort(pa.begin(), pa.end(), less);
  std::sort(pb.begin(), pb.end(), less);
  std::vector<Vec3> common;
  std::set_intersection(pa.begin(), pa.end(), pb.begin(), pb.end(), std::back_inserter(common), less);
  return common.size();
}

}  // namespace cutaway::fixtures
