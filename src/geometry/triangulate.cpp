#include "cutaway/geometry/triangulate.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>
#include <cstdint>
#include <deque>
#include <string>

#include "cutaway/error.h"

namespace cutaway::geometry {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
// Index of the first input point at this vertex; unset until a point lands there.
struct VertexInfo {
  std::uint32_t index = UINT32_MAX;
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, K>;
using Fbb = CGAL::Triangulation_face_base_with_info_2<int, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbb>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// No_constraint_intersection_tag: crossing constraints throw instead of adding Steiner points.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;

}  // namespace

double Triangulation2::area() const {
  double a = 0;
  for (const auto& t : triangles) {
    const Vec2 &p = vertices[t[0]], &q = vertices[t[1]], &r = vertices[t[2]];
    a += 0.5 * ((q - p).x() * (r - p).y() - (q - p).y() * (r - p).x());
  }
  return a;
}

Triangulation2 triangulateLoops(const std::vector<std::vector<Vec2>>& loops) {
  Triangulation2 out;
  Cdt cdt;
  std::vector<std::pair<K::Point_2, VertexInfo>> points;
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const auto& loop = loops[l];
    if (loop.size() < 3)
      throw Error(ErrorCode::InvalidArgument, "triangulate: loop " + std::to_string(l) + " has " +
                                                  std::to_string(loop.size()) + " points; at least 3 are needed");
    for (std::size_t i = 0; i < loop.size(); ++i) {
      if (!loop[i].allFinite())
        throw Error(ErrorCode::InvalidArgument, "triangulate: loop " + std::to_string(l) + " point " +
                                                    std::to_string(i) + " is not finite");
      points.emplace_back(K::Point_2(loop[i].x(), loop[i].y()), VertexInfo{static_cast<std::uint32_t>(out.vertices.size())});
      out.vertices.push_back(loop[i]);
    }
  }
  // Range insertion sorts the points spatially first: O(n log n) instead of a walk per point.
  cdt.insert(points.begin(), points.end());
  std::vector<Cdt::Vertex_handle> handles(points.size());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) handles[v->info().index] = v;
  Cdt::Face_handle hint;
  for (std::size_t i = 0; i < handles.size(); ++i) {
    // A repeated point kept another index; find the vertex it merged into.
    if (handles[i] == Cdt::Vertex_handle()) handles[i] = cdt.insert(points[i].first, hint);
    hint = handles[i]->face();
  }
  try {
    std::size_t base = 0;
    for (const auto& loop : loops) {
      for (std::size_t i = 0; i < loop.size(); ++i) {
        auto a = handles[base + i], b = handles[base + (i + 1) % loop.size()];
        if (a != b) cdt.insert_constraint(a, b);
      }
      base += loop.size();
    }
  } catch (const Cdt::Intersection_of_constraints_exception&) {
    throw Error(ErrorCode::InvalidArgument,
                "triangulate: loop edges cross or overlap; loops must be simple and disjoint");
  }
  // Nesting depth by flood fill from the infinite face: crossing a constrained edge adds one.
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = -1;
  std::deque<std::pair<Cdt::Face_handle, int>> queue{{cdt.infinite_face(), 0}};
  std::deque<Cdt::Face_handle> border;
  while (!queue.empty()) {
    auto [f, depth] = queue.front();
    queue.pop_front();
    if (f->info() != -1) continue;
    // Fill one depth level completely before going deeper.
    std::deque<Cdt::Face_handle> level{f};
    f->info() = depth;
    while (!level.empty()) {
      auto g = level.front();
      level.pop_front();
      for (int i = 0; i < 3; ++i) {
        auto n = g->neighbor(i);
        if (n->info() != -1) continue;
        if (cdt.is_constrained(Cdt::Edge(g, i))) {
          queue.push_back({n, depth + 1});
        } else {
          n->info() = depth;
          level.push_back(n);
        }
      }
    }
  }
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info() % 2 != 1) continue;
    out.triangles.push_back({f->vertex(0)->info().index, f->vertex(1)->info().index, f->vertex(2)->info().index});
  }
  return out;
}

Triangulation2 triangulatePolygon(const PolygonWithHoles& polygon) {
  std::vector<std::vector<Vec2>> loops;
  loops.reserve(polygon.holes.size() + 1);
  loops.push_back(polygon.outer);
  loops.insert(loops.end(), polygon.holes.begin(), polygon.holes.end());
  return triangulateLoops(loops);
}

}  // namespace cutaway::geometry
