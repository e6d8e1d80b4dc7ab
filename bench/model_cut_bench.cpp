// The cut explorer's update while a plane is dragged: a whole-Model cut with prepared cutters,
// on a sketched blob (Created at 256^3, 117k triangles), against preparing them each time.

#include <benchmark/benchmark.h>

#include "cutaway/cut/model_cut.h"
#include "cutaway/model/operation.h"
#include "fixtures/organ_model.h"
#include "fixtures/sketch_fixtures.h"

using namespace cutaway;

namespace {
const model::Model& sketched() {
  static const model::Model m = [] {
    model::Model out;
    model::applyOperation(out, model::Operation{"create", {fixtures::circleStroke(200, 300, 300, false, 160, 0.1, 3)}, fixtures::frontCamera(600),
                                                {{"resolution", 256}}});
    return out;
  }();
  return m;
}

// The cut-at-scale organ (body and vessels subdivided 3 times: 1.31M triangles) as a Model of
// two regions, the vessels one region of 72 tubes.
const model::Model& scanSized() {
  static const model::Model m = [] {
    const auto o = fixtures::scaledOrgan(3);
    model::Model out;
    model::Region organ;
    organ.name = "organ";
    organ.surface = std::make_shared<const geometry::Mesh>(o.outer);
    out.add(std::move(organ));
    geometry::Mesh all;
    for (const auto& v : o.vessels) all.append(v);
    model::Region vessels;
    vessels.name = "vessels";
    vessels.surface = std::make_shared<const geometry::Mesh>(std::move(all));
    out.add(std::move(vessels));
    return out;
  }();
  return m;
}
}  // namespace

static void BM_ModelCut_Prepare(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(cut::ModelCutter(sketched()));
  state.counters["triangles"] = double(sketched().triangleCount());
}
BENCHMARK(BM_ModelCut_Prepare)->Unit(benchmark::kMillisecond)->Iterations(5);

// One drag step: a copy of the model (shared surfaces) re-cut by a moved plane.
static void BM_ModelCut_DragStep(benchmark::State& state) {
  const cut::ModelCutter cutter(sketched());
  double d = -0.2;
  for (auto _ : state) {
    model::Model m = sketched();
    cutter.cut({cut::Plane{Vec3(0.6, 0.1, 0.8), d}}, m);
    d = d > 0.2 ? -0.2 : d + 0.01;
    benchmark::DoNotOptimize(m);
  }
  state.counters["triangles"] = double(sketched().triangleCount());
}
BENCHMARK(BM_ModelCut_DragStep)->Unit(benchmark::kMillisecond)->Iterations(20)->Repetitions(3)->ReportAggregatesOnly(true);

static void BM_ModelCut_PrepareScanSized(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(cut::ModelCutter(scanSized()));
  state.counters["triangles"] = double(scanSized().triangleCount());
}
BENCHMARK(BM_ModelCut_PrepareScanSized)->Unit(benchmark::kMillisecond)->Iterations(3);

// The full drag step (every region's solid, normals and the Model's copies) at scan size.
static void BM_ModelCut_DragStepScanSized(benchmark::State& state) {
  const cut::ModelCutter cutter(scanSized());
  double d = -0.2;
  for (auto _ : state) {
    model::Model m = scanSized();
    cutter.cut({cut::Plane{Vec3(0.1, 0.2, 1.0), d}}, m);
    d = d > 0.2 ? -0.2 : d + 0.01;
    benchmark::DoNotOptimize(m);
  }
  state.counters["triangles"] = double(scanSized().triangleCount());
}
BENCHMARK(BM_ModelCut_DragStepScanSized)->Unit(benchmark::kMillisecond)->Iterations(10)->Repetitions(3)->ReportAggregatesOnly(true);

// The drag step with the caps alone (ModelCutter::cutCaps; the renderer clips the surfaces) at
// scan size: the organ's caps and the vessels' own, side by side.
static void BM_ModelCut_CapsStepScanSized(benchmark::State& state) {
  const cut::ModelCutter cutter(scanSized());
  cut::ModelCaps caps;
  double d = -0.2;
  std::size_t touched = 0;
  cutter.cutCaps({cut::Plane{Vec3(0.1, 0.2, 1.0), d}}, caps);  // the indexes, built on first use
  for (auto _ : state) {
    cutter.cutCaps({cut::Plane{Vec3(0.1, 0.2, 1.0), d}}, caps);
    d = d > 0.2 ? -0.2 : d + 0.01;
    touched = caps.touchedTriangles;
    benchmark::DoNotOptimize(caps.regions.data());
  }
  state.counters["triangles"] = double(scanSized().triangleCount());
  state.counters["touched"] = double(touched);
}
BENCHMARK(BM_ModelCut_CapsStepScanSized)->Unit(benchmark::kMillisecond)->Iterations(20)->Repetitions(3)->ReportAggregatesOnly(true);
