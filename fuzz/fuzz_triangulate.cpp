// libFuzzer target for the cap triangulation (build with the `fuzz` preset): bytes become
// loops of points on a small integer grid, where repeated points, collinear runs, touching and
// crossing loops are common. Either the loops are refused with an Error, or every triangle is
// counter-clockwise and uses input points only.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "cutaway/error.h"
#include "cutaway/geometry/triangulate.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<cutaway::Vec2> points;
  std::vector<std::uint32_t> sizes;
  std::size_t i = 0;
  while (i < size && sizes.size() < 8) {
    const std::uint32_t n = 3 + data[i++] % 30;  // each loop: a size byte, then n (x, y) bytes
    std::uint32_t taken = 0;
    for (; taken < n && i + 1 < size; ++taken, i += 2) points.emplace_back(double(data[i] % 32), double(data[i + 1] % 32));
    if (taken < 3) {
      points.resize(points.size() - taken);
      break;
    }
    sizes.push_back(taken);
  }
  cutaway::geometry::LoopTriangulator triangulator;
  std::vector<cutaway::Tri> triangles;
  try {
    triangulator.triangulate(points, sizes, triangles);
  } catch (const cutaway::Error&) {
    return 0;  // crossing or overlapping loop edges: refused with a message
  }
  for (const auto& t : triangles) {
    for (auto v : t)
      if (v >= points.size()) std::abort();
    const cutaway::Vec2 &a = points[t[0]], &b = points[t[1]], &c = points[t[2]];
    if ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x() <= 0) std::abort();
  }
  return 0;
}
