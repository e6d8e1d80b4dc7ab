// Repeat module: the repetition analysis of a depth buffer and the paste along handles
// (copy-paste paper). Targets in issue 15: the analysis of a 1024 x 1024 depth buffer at most
// 50 ms (aim 20; the paper's literal sums are about 1.07e9 multiply-adds), a paste of 1,000,000
// points at most 30 ms on 2 cores. Sources: a 12-picket fence (tests/fixtures/repeat_fixtures.h).

#include <benchmark/benchmark.h>

#include "cutaway/repeat/depth_image.h"
#include "cutaway/repeat/paste.h"
#include "cutaway/repeat/repetition.h"
#include "cutaway/repeat/source.h"
#include "cutaway/repeat/straighten.h"
#include "fixtures/repeat_fixtures.h"

using namespace cutaway;
using namespace cutaway::repeat;

namespace {

// A fence's depth image, `size` pixels square, the stroke across all of it.
struct FenceImage {
  DepthImage depth;
  RepetitionSpan span;
  explicit FenceImage(int size) {
    fixtures::FenceSpec spec;
    spec.pickets = 12;
    spec.height = 11.5;  // about square
    const geometry::Mesh fence = fixtures::makeFence(spec);
    geometry::Camera cam = itemCamera(fence.bounds(), size);
    cam.width = cam.height = size;
    depth = rasterizeDepth(fence, cam);
    span = RepetitionSpan{Axis::X, 0, double(size)};
  }
};

}  // namespace

// The spectrum alone (every whole wavelength from 2 to w/2, every raster).
static void BM_RepetitionSpectrum(benchmark::State& state) {
  const FenceImage image(int(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(repetitionSpectrum(image.depth, image.span));
  state.counters["rasters"] = image.depth.height;
}
BENCHMARK(BM_RepetitionSpectrum)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The paper's literal sums, for contrast (small sizes only: 1024 takes seconds).
static void BM_RepetitionSpectrumReference(benchmark::State& state) {
  const FenceImage image(int(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(repetitionSpectrumReference(image.depth, image.span));
}
BENCHMARK(BM_RepetitionSpectrumReference)->Arg(256)->Unit(benchmark::kMillisecond);

// The whole analysis as `cutaway repeat analyze` runs it: spectrum, peak, sub-pixel refinement,
// phase and cuts.
static void BM_AnalyzeRepetition(benchmark::State& state) {
  const FenceImage image(int(state.range(0)));
  int elements = 0;
  for (auto _ : state) elements = analyzeRepetition(image.depth, image.span).elements;
  state.counters["elements"] = elements;
}
BENCHMARK(BM_AnalyzeRepetition)->Arg(1024)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

// Pasting a point cloud of about `points` points along a curved path (one step of a handle edit).
static void BM_Paste(benchmark::State& state) {
  fixtures::FenceSpec spec;
  spec.pickets = 6;
  const geometry::Mesh fence = fixtures::makeFence(spec);
  const geometry::Mesh cloud = sampleSurface(fence, std::size_t(state.range(0)), 1);
  ElementSplit split = wholeSource(cloud, Axis::X);
  split.start = -0.25, split.end = 5.75, split.elements = 6, split.wavelengthPixels = 100;  // the fence's own pickets
  Handles h;
  for (int i = 0; i <= 32; ++i) h.path.emplace_back(8 * std::cos(i * 0.75 / 32), 0, 8 * std::sin(i * 0.75 / 32));  // 6 long: 6 elements
  h.verticalFrom = h.path.front();
  h.verticalTo = h.path.front() + Vec3(0, 3, 0);
  // As a handle edit runs it: the source split once, the result's arrays kept.
  const Paster paster(cloud, split);
  PasteResult result;
  for (auto _ : state) paster.paste(h, {}, result);
  state.counters["points_out"] = double(result.mesh.positions.size());
}
BENCHMARK(BM_Paste)->Arg(1000000)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The straightening stroke (Figure 2): an 8-picket fence bent along an arc of radius 5,
// straightened along the arc in its item window (1024 pixels wide): the depth image, the
// coarse 40-pixel mesh, ARAP step 1 and every point carried. Arg 0: the fence mesh itself
// (80 vertices: its boxes' corners); otherwise a cloud of that many points sampled on it.
static void BM_Straighten(benchmark::State& state) {
  fixtures::FenceSpec spec;
  spec.pickets = 8;
  const double radius = 5.0;
  const geometry::Mesh fence = fixtures::makeFence(spec);
  const geometry::Mesh source =
      fixtures::bendFence(state.range(0) == 0 ? fence : sampleSurface(fence, std::size_t(state.range(0)), 1), spec, radius);
  const geometry::Camera camera = itemCamera(source.bounds());
  std::vector<Vec2> pts;
  for (int i = 0; i <= 40; ++i)
    pts.push_back(camera.project(fixtures::bendFencePoint(Vec3(-0.2 + 7.9 * i / 40, 0.5 * spec.height, 0), spec, radius)).head<2>());
  const geometry::Stroke stroke(pts);
  for (auto _ : state) benchmark::DoNotOptimize(straighten(source, camera, stroke));
  state.counters["points"] = double(source.positions.size());
}
BENCHMARK(BM_Straighten)->Arg(0)->Arg(100000)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
