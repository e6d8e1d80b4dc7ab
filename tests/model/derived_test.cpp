// Derived data: kept beside a region's content, shared by copies, outside the content digest.

#include "cutaway/model/derived.h"

#include <gtest/gtest.h>

#include "cutaway/geometry/primitives.h"
#include "cutaway/model/model.h"

namespace cutaway::model {
namespace {

struct Counter {  // a derived kind without a digest of its own
  int value = 0;
};

std::shared_ptr<const GhostSurface> ghostOf(double radius) {
  return std::make_shared<const GhostSurface>(GhostSurface{geometry::makeUvSphere(radius, 16, 8)});
}

TEST(DerivedData, KeepsOneEntryPerTypeAndRemovesOnNull) {
  DerivedData d;
  EXPECT_TRUE(d.empty());
  EXPECT_EQ(d.get<GhostSurface>(), nullptr);
  const auto ghost = ghostOf(1.0);
  d.set(ghost);
  d.set(std::make_shared<const Counter>(Counter{3}));
  EXPECT_EQ(d.size(), 2u);
  EXPECT_EQ(d.get<GhostSurface>(), ghost);
  EXPECT_EQ(d.get<Counter>()->value, 3);
  d.set(std::make_shared<const Counter>(Counter{4}));
  EXPECT_EQ(d.size(), 2u);
  EXPECT_EQ(d.get<Counter>()->value, 4);
  d.reset<GhostSurface>();
  EXPECT_EQ(d.get<GhostSurface>(), nullptr);
  EXPECT_EQ(d.size(), 1u);
}

TEST(DerivedData, CopiesShareEntriesAndTheContentDigestIgnoresThem) {
  Model m;
  Region r;
  r.name = "r";
  r.surface = std::make_shared<const geometry::Mesh>(geometry::makeBox(Vec3(1, 1, 1)));
  m.add(r);
  const auto content = m.digest(), derived = m.derivedDigest();
  Model snapshot = m;
  m.region("r").derived.set(ghostOf(1.0));
  EXPECT_EQ(m.digest(), content);
  EXPECT_NE(m.derivedDigest(), derived);
  Model copy = m;  // an undo snapshot
  EXPECT_EQ(copy.region("r").derived.get<GhostSurface>().get(), m.region("r").derived.get<GhostSurface>().get());
  EXPECT_EQ(copy.derivedDigest(), m.derivedDigest());
  EXPECT_EQ(snapshot.derivedDigest(), derived);
  // A different ghost is a different derived digest; the order entries were set in is not.
  Model other = snapshot;
  other.region("r").derived.set(std::make_shared<const Counter>(Counter{1}));
  other.region("r").derived.set(ghostOf(1.0));
  Model reordered = snapshot;
  reordered.region("r").derived.set(ghostOf(1.0));
  reordered.region("r").derived.set(std::make_shared<const Counter>(Counter{1}));
  EXPECT_EQ(other.derivedDigest(), reordered.derivedDigest());
  reordered.region("r").derived.set(ghostOf(2.0));
  EXPECT_NE(other.derivedDigest(), reordered.derivedDigest());
}

}  // namespace
}  // namespace cutaway::model
