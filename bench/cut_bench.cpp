// Plane cuts at the paper's model size (liver 6,673 + vessels 22,662 triangles): geometry
// (cut + loops + cap triangulation), cap texture at grid 256 and 1024, and the whole cut.

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <span>

#include "cutaway/cut/cap_texture.h"
#include "cutaway/cut/plane_cut.h"
#include "fixtures/allocation_counter.h"  // allocations are counted per cut: a drag wants none
#include "fixtures/organ_model.h"

using namespace cutaway;
using cutaway::fixtures::allocationCount;

namespace {

struct OrganFixture {
  geometry::Mesh outer = fixtures::lumpyBlob(1, 82);
  std::vector<geometry::Mesh> vessels = fixtures::vesselField(3, 118, 48, outer);
  cut::PlaneCutter cutter{outer, vessels};
  std::size_t triangles() const {
    std::size_t n = outer.triangleCount();
    for (const auto& v : vessels) n += v.triangleCount();
    return n;
  }
};

OrganFixture& organ() {
  static OrganFixture f;
  return f;
}

// A plane through the vessel trunk, tilted a little; the offset moves with the iteration as a
// dragged plane would.
cut::Plane planeAt(int i) { return cut::Plane{Vec3(0.1, 0.2, 1.0), -0.02 + 0.002 * (i % 10)}; }

cut::OrthoImages tissueImages() {
  cut::OrthoImages im;
  for (io::Image* img : {&im.z, &im.y, &im.x}) {
    *img = io::Image(256, 256);
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < 256; ++x) {
        auto* p = img->pixel(x, y);
        p[0] = std::uint8_t(150 + (x ^ y) % 60), p[1] = std::uint8_t(60 + x % 40), p[2] = 50, p[3] = 255;
      }
  }
  im.bounds = organ().outer.bounds();
  return im;
}

struct TissueTexturing {
  cut::OrthoImages images = tissueImages();
  cut::CapMaterial material;
  cut::CapTextureOptions options;
  explicit TissueTexturing(int grid) {
    material.images = &images;
    options.columns = options.rows = grid;
  }
};

}  // namespace

static void BM_Cut_Geometry(benchmark::State& state) {
  auto& f = organ();
  int i = 0;
  cut::CutResult r;
  const cut::CutOptions options;
  // Warm-up: the cutter's and the result's buffers grow to the model's size once.
  for (int k = 0; k < 10; ++k) {
    const cut::Plane plane = planeAt(k);
    f.cutter.cut(std::span(&plane, 1), options, r);
  }
  const std::size_t before = allocationCount();
  for (auto _ : state) {
    const cut::Plane plane = planeAt(i++);
    f.cutter.cut(std::span(&plane, 1), options, r);
    benchmark::DoNotOptimize(r.solid.triangles.data());
  }
  state.counters["allocs_per_cut"] = double(allocationCount() - before) / double(state.iterations());
  state.counters["input_triangles"] = double(f.triangles());
  state.counters["loops"] = double(r.stats.loops);
  state.counters["cap_triangles"] = double(r.stats.capTriangles);
  state.counters["intersections"] = double(r.stats.intersectionPoints);
}
BENCHMARK(BM_Cut_Geometry)->Unit(benchmark::kMillisecond);

static void BM_Cut_Texture(benchmark::State& state) {
  auto& f = organ();
  const cut::CutResult r = f.cutter.cut({planeAt(0)});
  const TissueTexturing t(int(state.range(0)));
  cut::CapTexturer texturer;
  for (auto _ : state) benchmark::DoNotOptimize(texturer.texture(r.solid, cut::kGroupCap, r.frames[0], t.material, t.options).coveredTexels);
}
BENCHMARK(BM_Cut_Texture)->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond);

static void BM_Cut_Total(benchmark::State& state) {
  auto& f = organ();
  const TissueTexturing t(int(state.range(0)));
  cut::CapTexturer texturer;
  cut::CutResult r;
  const cut::CutOptions options;
  auto once = [&](int k) {
    const cut::Plane plane = planeAt(k);
    f.cutter.cut(std::span(&plane, 1), options, r);
    return texturer.texture(r.solid, cut::kGroupCap, r.frames[0], t.material, t.options).coveredTexels;
  };
  for (int k = 0; k < 10; ++k) once(k);
  int i = 0;
  const std::size_t before = allocationCount();
  for (auto _ : state) benchmark::DoNotOptimize(once(i++));
  state.counters["allocs_per_cut"] = double(allocationCount() - before) / double(state.iterations());
}
BENCHMARK(BM_Cut_Total)->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond);

static void BM_Cut_Octant(benchmark::State& state) {
  auto& f = organ();
  const std::vector<cut::Plane> planes{cut::Plane{Vec3(1, 0, 0), 0}, cut::Plane{Vec3(0, 1, 0), 0}, cut::Plane{Vec3(0, 0, 1), 0}};
  cut::CutResult r;
  for (int k = 0; k < 3; ++k) f.cutter.cut(planes, {}, r);
  const std::size_t before = allocationCount();
  for (auto _ : state) {
    f.cutter.cut(planes, {}, r);
    benchmark::DoNotOptimize(r.solid.triangles.data());
  }
  state.counters["allocs_per_cut"] = double(allocationCount() - before) / double(state.iterations());
}
BENCHMARK(BM_Cut_Octant)->Unit(benchmark::kMillisecond);

// The same organ at scan size (cut-at-scale issue): a body with 72 vessels subdivided 1, 2 and
// 3 times (82k, 327k and 1.31M triangles); the cut's cost should grow no faster than that.
namespace {
struct ScaledCutter {
  std::unique_ptr<cut::PlaneCutter> cutter;
  std::size_t triangles = 0;
};
const ScaledCutter& scaledCutter(int levels) {
  static std::map<int, ScaledCutter> cutters;
  ScaledCutter& c = cutters[levels];
  if (!c.cutter) {
    const auto o = fixtures::scaledOrgan(levels);
    c.triangles = o.triangles();
    c.cutter = std::make_unique<cut::PlaneCutter>(o.outer, o.vessels);
  }
  return c;
}
}  // namespace

static void BM_Cut_GeometryAtScale(benchmark::State& state) {
  const ScaledCutter& scaled = scaledCutter(int(state.range(0)));
  const cut::PlaneCutter& cutter = *scaled.cutter;
  cut::CutResult r;
  const cut::CutOptions options;
  for (int k = 0; k < 3; ++k) {
    const cut::Plane plane = planeAt(k);
    cutter.cut(std::span(&plane, 1), options, r);
  }
  int i = 0;
  for (auto _ : state) {
    const cut::Plane plane = planeAt(i++);
    cutter.cut(std::span(&plane, 1), options, r);
    benchmark::DoNotOptimize(r.solid.triangles.data());
  }
  state.counters["input_triangles"] = double(scaled.triangles);
  state.counters["cap_points"] = double(r.stats.intersectionPoints);
}
BENCHMARK(BM_Cut_GeometryAtScale)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// A drag step's geometry at scan size: only the caps (PlaneCutter::cutCaps), from the triangles
// the index finds near the plane, while the renderer clips the surfaces.
static void BM_Cut_CapsAtScale(benchmark::State& state) {
  const ScaledCutter& scaled = scaledCutter(int(state.range(0)));
  cut::CapsResult r;
  for (int k = 0; k < 3; ++k) {
    const cut::Plane plane = planeAt(k);
    scaled.cutter->cutCaps(std::span(&plane, 1), r);
  }
  int i = 0;
  for (auto _ : state) {
    const cut::Plane plane = planeAt(i++);
    scaled.cutter->cutCaps(std::span(&plane, 1), r);
    benchmark::DoNotOptimize(r.caps.triangles.data());
  }
  state.counters["input_triangles"] = double(scaled.triangles);
  state.counters["touched_triangles"] = double(r.touchedTriangles);
  state.counters["candidates"] = double(r.candidateTriangles);
  state.counters["cap_triangles"] = double(r.stats.capTriangles);
}
BENCHMARK(BM_Cut_CapsAtScale)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);
