#include "cutaway/model/history.h"

#include "cutaway/error.h"

namespace cutaway::model {

History::History(Document document, const ProgressFn& progress) : mDocument(std::move(document)) {
  mSnapshots.emplace_back();
  mStateIds.push_back(0);
  OperationContext ctx{mDocument.baseDir, nullptr, {}};
  for (std::size_t i = 0; i < mDocument.operations.size(); ++i) {
    Model next = mSnapshots.back();
    const auto& op = mDocument.operations[i];
    try {
      applyOperation(next, op, ctx);
    } catch (const Error& e) {
      throw Error(e.code(), "operations[" + std::to_string(i) + "] (" + op.type + "): " + e.what());
    }
    mSnapshots.push_back(std::move(next));
    mStateIds.push_back(mNextId++);
    reportProgress(progress, double(i + 1) / double(mDocument.operations.size()), op.type);
  }
  mSavedId = mStateIds.back();
}

void History::apply(Operation op, nlohmann::json* report, const ProgressFn& progress) {
  Model next = mSnapshots.back();
  nlohmann::json local;
  if (!report) report = &local;
  applyOperation(next, op, OperationContext{mDocument.baseDir, report, progress});
  // What the handler decided and asks to be recorded (OperationContext::report).
  if (const auto it = report->find("record"); it != report->end() && it->is_object())
    for (const auto& [key, value] : it->items())
      if (!op.params.contains(key)) op.params[key] = value;
  mDocument.operations.push_back(std::move(op));
  mSnapshots.push_back(std::move(next));
  mStateIds.push_back(mNextId++);
  mRedo.clear();
}

void History::undo() {
  if (!canUndo()) throw Error(ErrorCode::InvalidArgument, "nothing to undo");
  mRedo.push_back(Undone{std::move(mDocument.operations.back()), std::move(mSnapshots.back()), mStateIds.back()});
  mDocument.operations.pop_back();
  mSnapshots.pop_back();
  mStateIds.pop_back();
}

void History::redo() {
  if (!canRedo()) throw Error(ErrorCode::InvalidArgument, "nothing to redo");
  Undone u = std::move(mRedo.back());
  mRedo.pop_back();
  mDocument.operations.push_back(std::move(u.op));
  mSnapshots.push_back(std::move(u.model));
  mStateIds.push_back(u.id);
}

}  // namespace cutaway::model
