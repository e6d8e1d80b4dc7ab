#pragma once
/// Undo and redo over a Document: every applied operation keeps a snapshot of the Model after
/// it (cheap: surfaces are shared and volume bricks are copy-on-write).

#include <vector>

#include "cutaway/model/document.h"
#include "cutaway/model/operation.h"

namespace cutaway::model {

class History {
 public:
  /// Starts from `document`, replaying it (throws like replay()).
  explicit History(Document document = {}, const ProgressFn& progress = {});

  const Model& model() const { return mSnapshots.back(); }
  const Document& document() const { return mDocument; }
  Document& document() { return mDocument; }

  /// Applies and records `op`; clears the redo list. On error nothing changes. `report`, when
  /// given, receives the operation's report (OperationContext::report); `progress` is passed to
  /// the handler (OperationContext::progress), and a cancel leaves everything as it was.
  void apply(Operation op, nlohmann::json* report = nullptr, const ProgressFn& progress = {});
  bool canUndo() const { return !mDocument.operations.empty(); }
  bool canRedo() const { return !mRedo.empty(); }
  /// Steps back one operation; the Model becomes bit-identical to what it was before it.
  void undo();
  /// Re-applies the last undone operation.
  void redo();
  /// How many undone operations redo() can bring back.
  std::size_t redoCount() const { return mRedo.size(); }
  /// The undone operation that the (k + 1)-th redo() from now re-applies (k < redoCount()).
  const Operation& undone(std::size_t k) const { return mRedo[mRedo.size() - 1 - k].op; }

  /// Whether there are operations since the last markSaved().
  bool dirty() const { return mStateIds.back() != mSavedId; }
  void markSaved() { mSavedId = mStateIds.back(); }
  /// Marks the current state as not saved anywhere (a recovered document).
  void markUnsaved() { mSavedId = ~std::uint64_t(0); }

 private:
  Document mDocument;
  struct Undone {
    Operation op;
    Model model;
    std::uint64_t id;
  };
  std::vector<Model> mSnapshots;  // mSnapshots[i] = model after i operations
  std::vector<std::uint64_t> mStateIds;  // a distinct id for every state ever reached
  std::vector<Undone> mRedo;
  std::uint64_t mNextId = 1;
  std::uint64_t mSavedId = 0;
};

}  // namespace cutaway::model
