// Bricked grid: writing a solid interior, snapshot copies, and content digests.

#include <benchmark/benchmark.h>

#include "cutaway/volume/grid.h"

using namespace cutaway;
using volume::Index3;
using volume::ScalarGrid;

namespace {
// A ball of signed distances: interior bricks become uniform, shell bricks are allocated.
ScalarGrid ballGrid(int n) {
  ScalarGrid g(Index3(n, n, n), 1.0f);
  const double c = 0.5 * (n - 1), r = 0.4 * n;
  for (std::size_t b = 0; b < g.brickCount(); ++b) {
    Index3 bc = g.brickCoord(b) * ScalarGrid::kBrickSize;
    auto& brick = g.writableBrick(b);
    for (int k = 0; k < 8; ++k)
      for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) {
          double dx = bc.x() + i - c, dy = bc.y() + j - c, dz = bc.z() + k - c;
          brick[ScalarGrid::voxelOffset(i, j, k)] = float(std::sqrt(dx * dx + dy * dy + dz * dz) - r);
        }
  }
  return g;
}
}  // namespace

static void BM_GridWriteBall(benchmark::State& state) {
  const int n = int(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(ballGrid(n));
  state.SetItemsProcessed(state.iterations() * std::int64_t(n) * n * n);
}
BENCHMARK(BM_GridWriteBall)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond);

static void BM_GridSnapshotCopy512(benchmark::State& state) {
  ScalarGrid g(Index3(512, 512, 512), 1.0f);
  for (int i = 0; i < 512; i += 2) g.set(i, i, 256, -1.0f);  // a few hundred allocated bricks
  for (auto _ : state) {
    ScalarGrid copy = g;  // undo snapshot: one pointer per brick
    benchmark::DoNotOptimize(copy);
  }
  state.counters["bricks"] = double(g.brickCount());
}
BENCHMARK(BM_GridSnapshotCopy512)->Unit(benchmark::kMicrosecond);

static void BM_GridDigest256(benchmark::State& state) {
  ScalarGrid g = ballGrid(256);
  for (auto _ : state) {
    Digest d;
    g.digest(d);
    benchmark::DoNotOptimize(d.result());
  }
}
BENCHMARK(BM_GridDigest256)->Unit(benchmark::kMillisecond);
