// Sketch modeling: one Create (inflate + CSG + surface extraction + smoothing) and full surface
// extraction throughput.

#include <benchmark/benchmark.h>

#include <cmath>

#include "cutaway/model/operation.h"
#include "cutaway/sketch/sketch_volume.h"
#include "cutaway/volume/surface_extraction.h"
#include "fixtures/sketch_fixtures.h"

using namespace cutaway;

namespace {

geometry::Camera camera() { return fixtures::frontCamera(600); }

geometry::Stroke blob(double cx, double cy, double r) { return fixtures::circleStroke(r, cx, cy, false, 160, 0.1, 3); }

// A model with one blob, the starting point of each measured Create.
model::Model startModel(int resolution) {
  model::Model m;
  model::applyOperation(m, model::Operation{"create", {blob(300, 300, 200)}, camera(), {{"resolution", resolution}}});
  return m;
}

}  // namespace

static void BM_Sketch_CreateOperation(benchmark::State& state) {
  const int n = int(state.range(0));
  const model::Model start = startModel(n);
  const model::Operation add{"create", {blob(420, 200, 90)}, camera(), {{"resolution", n}}};
  std::size_t triangles = 0;
  for (auto _ : state) {
    model::Model m = start;  // snapshot copy: shared bricks
    model::applyOperation(m, add);
    triangles = m.region("body").surface->triangleCount();
  }
  state.counters["triangles"] = double(triangles);
}
BENCHMARK(BM_Sketch_CreateOperation)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond)->Iterations(5);

// The case: one Create on a blob of about 20k triangles (a volume with room around it,
// scaled with the resolution so the blob has about the same triangle count at 256 and 512).
static void BM_Sketch_CreateOnSmallBlob(benchmark::State& state) {
  const int n = int(state.range(0));
  model::Model start;
  model::applyOperation(start, model::Operation{"create", {blob(300, 300, 150)}, camera(), {{"resolution", n}, {"domain", 5.66 * n / 256.0}}});
  const model::Operation add{"create", {blob(400, 220, 60)}, camera(), {}};
  std::size_t triangles = 0;
  for (auto _ : state) {
    model::Model m = start;
    model::applyOperation(m, add);
    triangles = m.region("body").surface->triangleCount();
  }
  state.counters["triangles"] = double(triangles);
}
BENCHMARK(BM_Sketch_CreateOnSmallBlob)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond)->Iterations(5);

static void BM_Sketch_ExtractSurface(benchmark::State& state) {
  const int n = int(state.range(0));
  const model::Model m = startModel(n);
  const auto& grid = *m.region("body").volume;
  std::size_t triangles = 0;
  for (auto _ : state) triangles = volume::extractSurface(grid).triangleCount();
  state.counters["triangles"] = double(triangles);
  state.counters["Mvoxels/s"] = benchmark::Counter(double(n) * n * n * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Sketch_ExtractSurface)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond);
