// Deform module: as-rigid-as-possible 2D manipulation (Igarashi et al. 2005). Targets in issue
// 14: at 10,000 vertices at most 30 ms to factor after a handle is added and at most 3 ms per
// drag (aim 1 ms); at 2,000 vertices at most 0.5 ms per drag. Meshes are tessellated screen
// rectangles (2:1), the handles a few anchors (Figure 16 of owada2008) or a stroke's worth
// (the copy-paste paper snaps a stroke's vertices). Medians of 5 repetitions.

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>

#include "cutaway/deform/arap_2d.h"
#include "cutaway/deform/barycentric.h"
#include "cutaway/deform/tessellate.h"

using namespace cutaway;
using namespace cutaway::deform;

namespace {

// A 2000 x 1000 pixel rectangle tessellated to about `vertices` vertices.
const Mesh2& screenMesh(int vertices) {
  static std::map<int, std::unique_ptr<Mesh2>> cache;
  auto& p = cache[vertices];
  if (!p) {
    TessellationOptions o;
    o.edgeLength = std::sqrt(2000.0 * 1000.0 / (0.866 * vertices));
    p = std::make_unique<Mesh2>(tessellateRectangle(Vec2(0, 0), Vec2(2000, 1000), o));
  }
  return *p;
}

int nearestVertex(const Mesh2& m, const Vec2& p) {
  int best = 0;
  for (int i = 1; i < int(m.vertices.size()); ++i)
    if ((m.vertices[i] - p).squaredNorm() < (m.vertices[best] - p).squaredNorm()) best = i;
  return best;
}

// `count` handles: anchors spread over the rectangle, or (count > 8) a horizontal stroke.
std::vector<int> handlesFor(const Mesh2& m, int count) {
  std::vector<int> ids;
  for (int k = 0; k < count; ++k) {
    const Vec2 p = count > 8 ? Vec2(200 + 1600.0 * k / (count - 1), 500) : Vec2(300 + 1400.0 * ((k * 5) % 8) / 7.0, 250 + 500.0 * (k % 2));
    const int v = nearestVertex(m, p);
    if (std::find(ids.begin(), ids.end(), v) == ids.end()) ids.push_back(v);
  }
  return ids;
}

}  // namespace

// Preparing after one handle is added to `handles` - 1 (what a click on a new anchor costs):
// a bordered update of the factor of the other handles.
static void BM_ArapFactor(benchmark::State& state) {
  const Mesh2& m = screenMesh(int(state.range(0)));
  ArapOptions o;
  o.scaleAdjustment = state.range(1) == 2;
  const std::vector<int> handles = handlesFor(m, int(state.range(2)));
  ArapDeformer d(o);
  d.setMesh(m);
  std::vector<int> base(handles.begin(), handles.end() - 1);
  d.setHandles(base);
  const int added = handles.back();
  for (auto _ : state) {
    d.addHandle(added, m.vertices[added]);
    state.PauseTiming();
    d.removeHandle(added);
    state.ResumeTiming();
  }
  state.counters["vertices"] = double(m.vertices.size());
  state.counters["handles"] = double(handles.size());
}
BENCHMARK(BM_ArapFactor)
    ->ArgNames({"vertices", "steps", "handles"})
    ->Args({2000, 1, 5})
    ->Args({2000, 2, 5})
    ->Args({10000, 1, 5})
    ->Args({10000, 2, 5})
    ->Args({10000, 2, 40})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.3)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// The first factorization of a mesh's handle set (and any set that changes more than 24
// handles at once): what a fresh deformation costs besides setMesh.
static void BM_ArapFactorFresh(benchmark::State& state) {
  const Mesh2& m = screenMesh(int(state.range(0)));
  ArapOptions o;
  o.scaleAdjustment = state.range(1) == 2;
  const std::vector<int> handles = handlesFor(m, 5);
  ArapDeformer d(o);
  for (auto _ : state) {
    state.PauseTiming();
    d.setMesh(m);
    state.ResumeTiming();
    d.setHandles(handles);
  }
}
BENCHMARK(BM_ArapFactorFresh)
    ->ArgNames({"vertices", "steps"})
    ->Args({2000, 2})
    ->Args({10000, 1})
    ->Args({10000, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// One drag: the last handle moves, every vertex is solved for.
static void BM_ArapDrag(benchmark::State& state) {
  const Mesh2& m = screenMesh(int(state.range(0)));
  ArapOptions o;
  o.scaleAdjustment = state.range(1) == 2;
  const std::vector<int> handles = handlesFor(m, int(state.range(2)));
  ArapDeformer d(o);
  d.setMesh(m);
  d.setHandles(handles);
  std::vector<Vec2> targets = d.handleTargets(), out;
  d.deform(targets, out);
  const Vec2 start = targets.back();
  int frame = 0;
  for (auto _ : state) {
    ++frame;
    targets.back() = start + Vec2(150 * std::sin(0.05 * frame), 100 * std::cos(0.07 * frame));
    d.deform(targets, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["vertices"] = double(m.vertices.size());
}
BENCHMARK(BM_ArapDrag)
    ->ArgNames({"vertices", "steps", "handles"})
    ->Args({2000, 1, 5})
    ->Args({2000, 2, 5})
    ->Args({10000, 1, 5})
    ->Args({10000, 2, 5})
    ->Args({10000, 1, 40})
    ->Args({10000, 2, 40})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.3)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// Setting up a mesh (validation, matrices, the fill-reducing ordering): once per deformation.
static void BM_ArapSetMesh(benchmark::State& state) {
  const Mesh2& m = screenMesh(int(state.range(0)));
  for (auto _ : state) {
    ArapDeformer d;
    d.setMesh(m);
  }
}
BENCHMARK(BM_ArapSetMesh)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.3)->Repetitions(5)->ReportAggregatesOnly(true);

// The screen tessellation itself.
static void BM_ArapTessellate(benchmark::State& state) {
  TessellationOptions o;
  o.edgeLength = std::sqrt(2000.0 * 1000.0 / (0.866 * double(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(tessellateRectangle(Vec2(0, 0), Vec2(2000, 1000), o));
}
BENCHMARK(BM_ArapTessellate)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.3)->Repetitions(5)->ReportAggregatesOnly(true);

// Carrying 100,000 points (a surface's vertices, bound once) through a deformed 10,000-vertex
// screen mesh: the live preview's cost per frame besides the drag.
static void BM_ArapMapPoints(benchmark::State& state) {
  const Mesh2& m = screenMesh(10000);
  const MeshLocator locator(m);
  std::vector<Vec2> points;
  for (int k = 0; k < int(state.range(0)); ++k) points.emplace_back(100 + std::fmod(k * 37.77, 1800.0), 100 + std::fmod(k * 13.31, 800.0));
  std::vector<PointLocation> located;
  locator.locate(points, located);
  std::vector<Vec2> deformed = m.vertices, out(points.size());
  for (auto& v : deformed) v += Vec2(0.01 * v.y(), 0);
  for (auto _ : state) {
    for (std::size_t k = 0; k < points.size(); ++k) out[k] = locator.map(located[k], points[k], deformed);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_ArapMapPoints)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.3)->Repetitions(5)->ReportAggregatesOnly(true);
