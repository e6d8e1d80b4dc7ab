// Deform module: as-rigid-as-possible 2D manipulation (Igarashi et al. 2005). Targets in issue
// 14: at 10,000 vertices at most 30 ms to factor after a handle is added and at most 3 ms per
// drag (aim 1 ms); at 2,000 vertices at most 0.5 ms per drag. Meshes are tessellated screen
// rectangles (2:1), the handles a few anchors (Figure 16 of owada2008) or a stroke's worth
// (the copy-paste paper snaps a stroke's vertices). Medians of 5 repetitions.

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include "cutaway/deform/arap_2d.h"
#include "cutaway/deform/barycentric.h"
#include "cutaway/deform/model_deform.h"
#include "cutaway/deform/tessellate.h"
#include "cutaway/model/document.h"
#include "cutaway/model/operation.h"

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

// ---------------------------------------------------------------- deforming a painted Model
// owada2008 Figure 8: the painted peach of Figure 1c-e (examples/owada2008-fig1c-e-peach-
// painted.json: skin, flesh and stone divided on the section, fibers and dots painted,
// multiplied), voxelized at 128 instead of 96, seen through the document's view (960 x 720).
// The user pins the bottom and the middle and pulls the top up and sideways.

namespace {

struct PaintedPeach {
  model::Model model;
  geometry::Camera camera;
  std::vector<Vec2> anchors{{480, 600}, {480, 360}, {480, 140}};
  std::vector<Vec2> targets{{480, 600}, {480, 360}, {540, 90}};
};

const PaintedPeach& paintedPeach() {
  static const PaintedPeach peach = [] {
    model::Document doc = model::Document::load(std::filesystem::path(CUTAWAY_SOURCE_DIR) / "examples/owada2008-fig1c-e-peach-painted.json");
    for (auto& op : doc.operations)
      if (op.type == "voxelize_region") op.params["resolution"] = 128;
    PaintedPeach p;
    p.model = model::replay(doc);
    p.camera = *doc.view;
    return p;
  }();
  return peach;
}

model::Operation deformOperation(const PaintedPeach& p) {
  model::Operation op;
  op.type = "deform";
  op.camera = p.camera;
  for (std::size_t i = 0; i < p.anchors.size(); ++i) {
    op.params["anchors"].push_back({p.anchors[i].x(), p.anchors[i].y()});
    op.params["targets"].push_back({p.targets[i].x(), p.targets[i].y()});
  }
  return op;
}

}  // namespace

// The whole deformation after release (issue 14: at most 1 s at 128): the screen mesh, every
// region's volume resampled, surfaces rebuilt, examples carried, particles synthesized again.
static void BM_DeformPaintedModel(benchmark::State& state) {
  const PaintedPeach& p = paintedPeach();
  const model::Operation op = deformOperation(p);
  nlohmann::json report;
  for (auto _ : state) {
    model::Model m = p.model;
    model::OperationContext ctx;
    ctx.report = &report;
    model::applyOperation(m, op, ctx);
    benchmark::DoNotOptimize(m);
  }
  for (const char* stage : {"arap", "volumes", "surfaces", "paint"}) state.counters[std::string(stage) + "_ms"] = report["ms"][stage].get<double>();
  state.counters["resynthesized"] = report["regions_resynthesized"].get<double>();
}
BENCHMARK(BM_DeformPaintedModel)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->Iterations(1);

// One step of a drag in Studio's Deform tool: the preview moves every region's surface
// vertices (the peach's three surfaces) with the screen mesh.
static void BM_DeformPreviewDrag(benchmark::State& state) {
  const PaintedPeach& p = paintedPeach();
  DeformPreview preview(p.model, p.camera);
  preview.setAnchors(p.anchors);
  model::Model out;
  std::size_t vertices = 0;
  for (const auto& r : p.model.regions())
    if (r.surface) vertices += r.surface->positions.size();
  int step = 0;
  for (auto _ : state) {
    std::vector<Vec2> targets = p.targets;
    targets.back() += Vec2(step % 7, step % 5);
    ++step;
    preview.deform(targets, out);
    benchmark::DoNotOptimize(out);
  }
  state.counters["surface_vertices"] = double(vertices);
  state.counters["mesh_vertices"] = double(preview.screenMesh().vertices.size());
}
BENCHMARK(BM_DeformPreviewDrag)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
