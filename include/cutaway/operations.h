#pragma once
/// The one place above all modules: it composes their Document operations. Replaying a
/// Document needs its operations registered; the CLI, Studio, the tests and the benchmarks call
/// registerBuiltinOperations() once before they do. Adding a module adds one line here
/// (src/operations.cpp) and nothing in the modules below.

namespace cutaway {

/// Registers every module's operations (region operations, sketch, cut, ...). Idempotent and
/// thread-safe.
void registerBuiltinOperations();

}  // namespace cutaway
