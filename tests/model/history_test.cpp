#include "cutaway/model/history.h"

#include <gtest/gtest.h>

#include "cutaway/error.h"

using namespace cutaway;
using namespace cutaway::model;

namespace {
Operation sphere(const std::string& name, double r) {
  return Operation{"add_primitive", {}, std::nullopt, {{"shape", "sphere"}, {"radius", r}, {"name", name}}};
}
}  // namespace

TEST(History, UndoRestoresBitIdenticalModelAndRedoReapplies) {
  History h;
  h.apply(sphere("a", 1.0));
  const auto afterA = h.model().digest();
  h.apply(sphere("b", 0.5));
  h.apply(Operation{"set_material", {}, std::nullopt, {{"region", "a"}, {"color", {0.1, 0.2, 0.3}}}});
  const auto afterAll = h.model().digest();
  h.undo();
  h.undo();
  EXPECT_EQ(h.model().digest(), afterA);
  EXPECT_EQ(h.document().operations.size(), 1u);
  EXPECT_TRUE(h.canRedo());
  h.redo();
  h.redo();
  EXPECT_EQ(h.model().digest(), afterAll);
  EXPECT_FALSE(h.canRedo());
  // The recorded document replays to the same model.
  EXPECT_EQ(replay(h.document()).digest(), afterAll);
}

TEST(History, ApplyAfterUndoDropsRedo) {
  History h;
  h.apply(sphere("a", 1.0));
  h.apply(sphere("b", 1.0));
  h.undo();
  h.apply(sphere("c", 1.0));
  EXPECT_FALSE(h.canRedo());
  EXPECT_TRUE(h.model().find("c").has_value());
  EXPECT_FALSE(h.model().find("b").has_value());
}

TEST(History, FailedOperationChangesNothing) {
  History h;
  h.apply(sphere("a", 1.0));
  const auto before = h.model().digest();
  EXPECT_THROW(h.apply(sphere("a", 2.0)), Error);  // duplicate name
  EXPECT_THROW(h.apply(Operation{"add_primitive", {}, std::nullopt, {{"shape", "sphere"}, {"radius", -1}}}), Error);
  EXPECT_THROW(h.apply(Operation{"no_such_op", {}, std::nullopt, {}}), Error);
  EXPECT_EQ(h.model().digest(), before);
  EXPECT_EQ(h.document().operations.size(), 1u);
}

TEST(History, DirtyTracksSavedState) {
  History h;
  EXPECT_FALSE(h.dirty());
  h.apply(sphere("a", 1.0));
  EXPECT_TRUE(h.dirty());
  h.markSaved();
  EXPECT_FALSE(h.dirty());
  h.undo();
  EXPECT_TRUE(h.dirty());
  h.redo();
  EXPECT_FALSE(h.dirty());
  h.undo();
  h.apply(sphere("b", 1.0));  // same operation count, different content
  EXPECT_TRUE(h.dirty());
  EXPECT_THROW(History().undo(), Error);
}
