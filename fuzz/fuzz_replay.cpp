// libFuzzer target: the input bytes choose a Document (fuzz/document_generator.h), which is
// replayed one operation at a time; any check it fails aborts the run with the problem.
//   cmake --preset fuzz && cmake --build --preset fuzz --target fuzz-replay
//   build/fuzz/bin/fuzz-replay -max_total_time=600 -timeout=30

#include <cstdio>
#include <cstdlib>

#include "cutaway/operations.h"
#include "document_generator.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool registered = (cutaway::registerBuiltinOperations(), true);
  (void)registered;
  cutaway::fuzz::ByteSource source(data, size);
  cutaway::fuzz::Generator<cutaway::fuzz::ByteSource> generate(source);
  const std::string problem = cutaway::fuzz::checkReplay(generate.operations(6), 20.0);
  if (!problem.empty()) {
    std::fprintf(stderr, "replay check failed: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}
