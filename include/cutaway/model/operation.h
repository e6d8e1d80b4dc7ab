#pragma once
/// The registry of Document operations. Each operation type is one handler that reads its
/// parameters and strokes and edits the Model. The registry starts empty: each module registers
/// its own (model::registerRegionOperations(), sketch::registerSketchOperations(), ...), and
/// cutaway::registerBuiltinOperations() (cutaway/operations.h) registers them all.

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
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

/// The input file an operation reads (its "path" parameter, resolved from ctx.baseDir when
/// relative). When the operation has a "digest" parameter (the file's, recorded when it was
/// first applied), throws Error(FileFormat) if the file's bytes have changed since, so a
/// changed file cannot silently change a replay; Error(FileNotFound) when it is missing.
std::filesystem::path inputFile(const Operation& op, const OperationContext& ctx);
/// The same, reading the file once: its bytes, checked against "digest" as inputFile() does;
/// `path` receives the resolved path.
std::string readInputFile(const Operation& op, const OperationContext& ctx, std::filesystem::path& path);

/// The digest a Document records for a file's bytes (16 hex digits).
std::string fileDigest(std::string_view bytes);
/// Throws Error(FileFormat) naming `file` when `bytes` no longer have the digest `expected`
/// (the file changed since the document was written).
void requireFileDigest(std::string_view bytes, const std::filesystem::path& file, const std::string& expected);

/// Registers a handler for `type` (replacing any earlier one).
void registerOperation(const std::string& type, OperationHandler handler);
/// Names of all registered operation types, sorted.
std::vector<std::string> operationTypes();
/// Applies one operation with the strong guarantee: on any exception `model` is unchanged.
/// Throws Error(InvalidArgument) for an unknown type or an invalid camera (Camera::validate),
/// and what requireStrokesInView throws, before the handler runs.
void applyOperation(Model& model, const Operation& op, const OperationContext& ctx = {});

/// Throws Error(InvalidStroke) naming the stroke, point and pixel when a stroke point of `op`
/// is not finite or lies more than a whole view's width or height outside op.camera's
/// viewport, and outside params.second_camera's too where there is one (a later stage's view;
/// a hand dragging past the window's edge stays well within either). applyOperation calls it
/// before the handler; operations without a camera are not checked.
void requireStrokesInView(const Operation& op);

}  // namespace cutaway::model
