#pragma once
/// The registry of Document operations. Each operation type is one handler that reads its
/// parameters and strokes and edits the Model. The registry starts empty: each module registers
/// its own (model::registerRegionOperations(), sketch::registerSketchOperations(), ...), and
/// cutaway::registerBuiltinOperations() (cutaway/operations.h) registers them all.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "cutaway/model/document.h"
#include "cutaway/progress.h"

namespace cutaway::model {

/// What a handler may read besides the operation itself.
struct OperationContext {
  std::filesystem::path baseDir;  ///< where relative paths resolve from
  /// Where a handler may write figures about what it did (counts, "ms" timings), for the CLI's
  /// --json output and Studio's status line; null: nobody asks. A "record" object in it holds
  /// parameters that History writes into the recorded operation (what the handler decided, such
  /// as the kind a stroke was taken as), which must not change what a replay gives.
  nlohmann::json* report = nullptr;
  /// Progress of a long handler (a synthesis); it may cancel (the handler then throws
  /// Error(Cancelled) and the model is unchanged). Empty: nobody watches.
  ProgressFn progress;
};

/// Edits `model` as `op` says. Handlers validate first and throw cutaway::Error naming the
/// parameter on bad input; applyOperation() guarantees the model is unchanged when they throw.
using OperationHandler = std::function<void(Model& model, const Operation& op, const OperationContext& ctx)>;

/// The camera `op`'s strokes were drawn in; throws Error(InvalidArgument) naming the operation
/// type when it has none.
const geometry::Camera& requireCamera(const Operation& op);

/// Registers a handler for `type` (replacing any earlier one).
void registerOperation(const std::string& type, OperationHandler handler);
/// Names of all registered operation types, sorted.
std::vector<std::string> operationTypes();
/// Applies one operation with the strong guarantee: on any exception `model` is unchanged.
/// Throws Error(InvalidArgument) for an unknown type.
void applyOperation(Model& model, const Operation& op, const OperationContext& ctx = {});

}  // namespace cutaway::model
