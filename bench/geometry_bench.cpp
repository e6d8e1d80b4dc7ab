// Geometry kernels: topology analysis and polygon triangulation.

#include <benchmark/benchmark.h>

#include <cmath>

#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/geometry/primitives.h"
#include "cutaway/geometry/triangulate.h"

using namespace cutaway;

static void BM_AnalyzeTopology_Sphere20k(benchmark::State& state) {
  geometry::Mesh m = geometry::makeUvSphere(1.0, 100, 101);  // ~20k triangles
  for (auto _ : state) benchmark::DoNotOptimize(geometry::analyzeTopology(m));
  state.counters["triangles"] = double(m.triangleCount());
}
BENCHMARK(BM_AnalyzeTopology_Sphere20k)->Unit(benchmark::kMillisecond);

static void BM_TriangulatePolygonWithHoles(benchmark::State& state) {
  const int n = int(state.range(0));
  std::vector<std::vector<Vec2>> loops(3);
  for (int i = 0; i < n; ++i) {
    double a = 2 * M_PI * i / n;
    loops[0].emplace_back(10 * std::cos(a), 6 * std::sin(a));
    loops[1].emplace_back(-4 + 2 * std::cos(-a), 2 * std::sin(-a));
    loops[2].emplace_back(4 + 2 * std::cos(-a), 2 * std::sin(-a));
  }
  for (auto _ : state) benchmark::DoNotOptimize(geometry::triangulateLoops(loops));
  state.counters["vertices"] = 3.0 * n;
}
BENCHMARK(BM_TriangulatePolygonWithHoles)->Arg(256)->Arg(2048)->Unit(benchmark::kMillisecond);
