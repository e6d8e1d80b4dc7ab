// Document replay and undo snapshots.

#include <benchmark/benchmark.h>

#include "cutaway/model/history.h"

using namespace cutaway;

static void BM_ReplayPrimitives(benchmark::State& state) {
  model::Document d;
  for (int i = 0; i < 8; ++i)
    d.operations.push_back(model::Operation{"add_primitive", {}, std::nullopt,
                                            {{"shape", i % 2 ? "torus" : "sphere"}, {"center", {2.0 * i, 0, 0}}}});
  for (auto _ : state) benchmark::DoNotOptimize(model::replay(d));
}
BENCHMARK(BM_ReplayPrimitives)->Unit(benchmark::kMillisecond);

static void BM_UndoRedo(benchmark::State& state) {
  model::History h;
  for (int i = 0; i < 16; ++i)
    h.apply(model::Operation{"add_primitive", {}, std::nullopt, {{"shape", "sphere"}, {"name", "s" + std::to_string(i)}}});
  for (auto _ : state) {
    h.undo();
    h.redo();
  }
}
BENCHMARK(BM_UndoRedo)->Unit(benchmark::kMicrosecond);

