// Seeded replay fuzzing (ctest label `fuzz`, not in the default run): random Documents from
// fuzz/document_generator.h, replayed with its checks. A failing sequence is written as a
// Document (replay-fuzz-<seed>.json in the working directory) to replay with `cutaway run`.
//   cutaway-replay-fuzz [runs = 200] [first seed = 1] [max operations = 8]

#include <cstdio>
#include <cstdlib>
#include <string>

#include "cutaway/operations.h"
#include "document_generator.h"

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 200;
  const unsigned first = argc > 2 ? unsigned(std::atoi(argv[2])) : 1u;
  const int maxOps = argc > 3 ? std::atoi(argv[3]) : 8;
  cutaway::registerBuiltinOperations();
  int failures = 0;
  for (int r = 0; r < runs; ++r) {
    const unsigned seed = first + unsigned(r);
    cutaway::fuzz::SeedSource source(seed);
    cutaway::fuzz::Generator<cutaway::fuzz::SeedSource> generate(source);
    const auto ops = generate.operations(maxOps);
    std::vector<std::string> log;
    const bool verbose = std::getenv("CUTAWAY_FUZZ_VERBOSE") != nullptr;
    if (verbose) {
      std::printf("seed %u: %zu operations\n", seed, ops.size());
      std::fflush(stdout);
    }
    const std::string problem = cutaway::fuzz::checkReplay(ops, 10.0, verbose ? &log : nullptr);
    for (const auto& line : log) std::printf("seed %u: %s\n", seed, line.c_str());
    if (problem.empty()) continue;
    ++failures;
    cutaway::model::Document d;
    d.operations = ops;
    const std::string file = "replay-fuzz-" + std::to_string(seed) + ".json";
    try {
      d.save(file);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "(could not write %s: %s)\n", file.c_str(), e.what());
    }
    std::printf("seed %u: %s (%s)\n", seed, problem.c_str(), file.c_str());
    std::fflush(stdout);
  }
  std::printf("%d of %d random documents failed a check\n", failures, runs);
  return failures ? 1 : 0;
}
