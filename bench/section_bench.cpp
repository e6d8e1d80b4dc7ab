// Section module: the exact distance transform and one division, stroke to updated regions
// and surfaces (owada2008; targets in issue 12: EDT 256^3 <= 150 ms, 512^3 <= 1.5 s; a division
// at 256^3 <= 300 ms offset/open, 500 ms sweep).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "cutaway/geometry/primitives.h"
#include "cutaway/memory.h"
#include "cutaway/model/operation.h"
#include "cutaway/section/distance_cache.h"
#include "cutaway/volume/distance_transform.h"

using namespace cutaway;

namespace {

// A ball's inside voxels, radius 0.4 n, as a mask.
std::vector<std::uint8_t> ballMask(int n) {
  std::vector<std::uint8_t> mask(std::size_t(n) * n * n);
  const double c = 0.5 * (n - 1), r = 0.4 * n;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) mask[std::size_t(i) + std::size_t(n) * (j + std::size_t(n) * k)] = std::hypot(i - c, j - c, k - c) < r;
  return mask;
}

model::Model voxelizedBall(int resolution) {
  model::Model m;
  model::Region r;
  r.name = "ball";
  r.surface = std::make_shared<const geometry::Mesh>(geometry::makeUvSphere(1.0, 128, 64));
  m.add(std::move(r));
  model::applyOperation(m, model::Operation{"voxelize_region", {}, std::nullopt, {{"region", "ball"}, {"resolution", resolution}}});
  return m;
}

nlohmann::json circlePoints(double cx, double r) {
  nlohmann::json pts = nlohmann::json::array();
  for (int i = 0; i < 64; ++i) pts.push_back({cx + r * std::cos(i * M_PI / 32), r * std::sin(i * M_PI / 32)});
  return pts;
}

}  // namespace

static void BM_SignedDistanceTransform(benchmark::State& state) {
  const int n = int(state.range(0));
  const auto mask = ballMask(n);
  std::vector<float> out;
  resizePrefaulted(out, mask.size());  // as signedDistanceField's workspace is (huge pages where the system has them)
  volume::DistanceTransform edt;
  edt.signedDistance(volume::Index3(n, n, n), mask.data(), 1.0, out.data());  // buffers mapped once
  for (auto _ : state) {
    edt.signedDistance(volume::Index3(n, n, n), mask.data(), 1.0, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(mask.size()));
}
BENCHMARK(BM_SignedDistanceTransform)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond)->UseRealTime();

// arg 0: offset (concentric circle), 1: sweep (off-center circle), 2: open (line across);
// arg 1: 0 = the region's distance field computed (the first divide of a region), 1 = it comes
// from section::cachedSignedDistance (the same region divided again: undo and redraw).
static void BM_Divide256(benchmark::State& state) {
  const model::Model base = voxelizedBall(256);
  nlohmann::json params = {{"plane", {0, 1, 0, 0}}};
  if (state.range(0) == 0) params["plane_points"] = circlePoints(0.0, 0.8);
  if (state.range(0) == 1) params["plane_points"] = circlePoints(0.3, 0.25);
  if (state.range(0) == 2) params["plane_points"] = {{0.2, -1.3}, {0.25, 0.0}, {0.2, 1.3}};
  const model::Operation op{"divide", {}, std::nullopt, params};
  std::map<std::string, std::vector<double>> steps;  // the operation's own ms per step, per iteration
  const bool warm = state.range(1) != 0;
  section::clearDistanceCache();
  if (warm) section::cachedSignedDistance(*base.region("ball").volume);
  for (auto _ : state) {
    if (!warm) {
      state.PauseTiming();
      section::clearDistanceCache();
      state.ResumeTiming();
    }
    model::Model m = base;
    nlohmann::json report;
    model::OperationContext ctx;
    ctx.report = &report;
    model::applyOperation(m, op, ctx);
    benchmark::DoNotOptimize(m.regions().data());
    for (const auto& [step, ms] : report["ms"].items()) steps[step].push_back(ms.get<double>());
  }
  for (auto& [step, ms] : steps) {  // median of the iterations, in ms
    std::sort(ms.begin(), ms.end());
    state.counters[step] = ms[ms.size() / 2];
  }
  state.SetLabel(std::string(state.range(0) == 0 ? "offset" : state.range(0) == 1 ? "sweep" : "open") + (warm ? ", distance cached" : ""));
}
BENCHMARK(BM_Divide256)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
