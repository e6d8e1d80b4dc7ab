// The benchmarks' main: the built-in operations registered, then Google Benchmark's runner.

#include <benchmark/benchmark.h>

#include "cutaway/operations.h"

int main(int argc, char** argv) {
  cutaway::registerBuiltinOperations();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
