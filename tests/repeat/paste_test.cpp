// Pasting along the two handles (copy-paste paper, sections 3.2 and 3.3, Figures 6, 7 and 9):
// as many whole elements as fit a straight path, every point within the element's half depth
// of a circular path, the height scaled by the vertical handle, the same handles giving the
// same count on two sources with the same element length, handles as a small file that round
// trips bit for bit, and bad input refused with its message.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/repeat/paste.h"
#include "fixtures/mesh_fixtures.h"
#include "fixtures/repeat_fixtures.h"

using namespace cutaway;
using namespace cutaway::repeat;

namespace {

// A fence of `pickets`, analyzed in its item window; the split is the analysis's.
struct AnalyzedFence {
  fixtures::FenceSpec spec;
  geometry::Mesh mesh;
  ElementSplit split;
  explicit AnalyzedFence(int pickets, double picketWidth = 0.5, double postWidth = 0, double noise = 0.01) {
    spec.pickets = pickets;
    spec.picketWidth = picketWidth;
    spec.postWidth = postWidth;
    spec.noise = noise;
    mesh = fixtures::makeFence(spec);
    const geometry::Camera cam = itemCamera(mesh.bounds(), 1024);
    const DepthImage depth = rasterizeDepth(mesh, cam);
    const RepetitionSpan span{Axis::X, cam.project(Vec3(0, 1.5, 0)).x(), cam.project(Vec3((pickets - 1) * spec.pitch + picketWidth, 1.5, 0)).x()};
    split = splitFromRepetition(mesh, cam, analyzeRepetition(depth, span), Axis::X);
  }
  double height() const { return mesh.bounds().size().y(); }
};

std::uint64_t digestOf(const geometry::Mesh& m) {
  Digest d;
  m.digest(d);
  return d.result();
}

Handles straight(double length, double height) {
  Handles h;
  h.path = {Vec3(2, 0, 1), Vec3(2 + length, 0, 1)};
  h.verticalFrom = Vec3(2, 0, 1);
  h.verticalTo = Vec3(2, height, 1);
  return h;
}

}  // namespace

TEST(Paste, AStraightHandleHoldsAsManyWholeElementsAsFit) {
  const AnalyzedFence fence(6);
  for (double length : {2.2, 4.0, 7.3, 11.6}) {
    const Handles h = straight(length, fence.height());
    const PasteResult r = paste(fence.mesh, fence.split, h);
    const int expected = int(std::lround((length - fence.split.headLength() - fence.split.tailLength()) / fence.split.elementLength()));
    EXPECT_EQ(r.repetitions, std::max(1, expected)) << "path " << length;
    EXPECT_NEAR(r.scale, 1.0, 1e-12);
    EXPECT_LE(std::abs(r.stretch), 0.5);
    const geometry::Box3 b = r.mesh.bounds();
    EXPECT_LE(b.hi.x() - b.lo.x(), length + 1e-9) << "the pasted fence stays on the path";
    EXPECT_GE(b.hi.x() - b.lo.x(), length - 0.5 * fence.split.elementLength() * (1 + r.stretch)) << "the pasted fence fills the path";
    EXPECT_NEAR(b.lo.y(), 0.0, 1e-9) << "it stands on the path";
  }
}

// Pasted back at its own length, a fence is its own surface again: no triangle lost or doubled
// where the elements were cut (the rails run through every cut).
TEST(Paste, PastedAtItsOwnLengthAFenceKeepsItsArea) {
  const AnalyzedFence fence(6);
  const ElementSplit& s = fence.split;
  const double own = std::max(s.hi, s.end) - std::min(s.lo, s.start);
  const PasteResult r = paste(fence.mesh, s, straight(own, fence.height()));
  EXPECT_EQ(r.repetitions, s.elements);
  EXPECT_NEAR(r.stretch, 0.0, 1e-9);
  EXPECT_NEAR(geometry::surfaceArea(r.mesh), geometry::surfaceArea(fence.mesh), 0.01 * geometry::surfaceArea(fence.mesh));
}

TEST(Paste, ACircularHandleBendsEveryPointAlongIt) {
  const AnalyzedFence fence(5);
  Handles h;
  const double radius = 6;
  for (int i = 0; i <= 48; ++i) {
    const double a = std::numbers::pi * i / 48;  // a half circle on the ground y = 0
    h.path.emplace_back(radius * std::cos(a), 0, radius * std::sin(a));
  }
  h.verticalFrom = h.path.front();
  h.verticalTo = h.path.front() + Vec3(0, 1.5 * fence.height(), 0);
  const PasteResult r = paste(fence.mesh, fence.split, h);
  EXPECT_NEAR(r.scale, 1.5, 1e-12);
  const double halfDepth = 0.5 * fence.mesh.bounds().size().z() * r.scale;
  double worst = 0;
  for (const Vec3& p : r.mesh.positions) worst = std::max(worst, std::abs(std::hypot(p.x(), p.z()) - radius));
  EXPECT_LE(worst, halfDepth * 1.05) << "a point strays from the arc by more than the element's half depth";
  EXPECT_EQ(r.repetitions, int(std::lround(std::numbers::pi * radius / r.scale / fence.split.elementLength())));
}

TEST(Paste, TheVerticalHandleScalesTheHeightLinearly) {
  const AnalyzedFence fence(4, 0.5, 0, 0.0);  // no noise: every element is as tall as the fence
  for (double factor : {0.5, 1.0, 2.0, 3.5}) {
    Handles h = straight(20.0, factor * fence.height());
    const PasteResult r = paste(fence.mesh, fence.split, h);
    EXPECT_NEAR(r.scale, factor, 1e-12);
    EXPECT_NEAR(r.mesh.bounds().size().y(), factor * fence.height(), 1e-9);
  }
}

TEST(Paste, OneHandleSetDressesSourcesOfTheSameStructureAlike) {
  const AnalyzedFence boards(6, 0.5), slats(9, 0.3);  // same pitch, other pickets and counts
  const Handles h = straight(8.4, 3.0);
  const PasteResult a = paste(boards.mesh, boards.split, h), b = paste(slats.mesh, slats.split, h);
  EXPECT_EQ(a.repetitions, b.repetitions);
  EXPECT_NE(digestOf(a.mesh), digestOf(b.mesh));
}

TEST(Paste, HandlesAreASmallFileThatRoundTripsBitForBit) {
  const AnalyzedFence fence(5);
  Handles h;
  for (int i = 0; i < 24; ++i) h.path.emplace_back(0.37 * i + 0.001 * i * i, 0.01 * std::sin(i), 0.21 * std::sqrt(double(i)));
  h.verticalFrom = h.path.front();
  h.verticalTo = h.path.front() + Vec3(0.001, 2.7182818, 0.002);
  fixtures::TempDir dir;
  saveHandles(dir.path() / "h.json", h);
  EXPECT_LT(std::filesystem::file_size(dir.path() / "h.json"), 2048u);
  const Handles back = loadHandles(dir.path() / "h.json");
  EXPECT_EQ(back.path, h.path);
  EXPECT_EQ(digestOf(paste(fence.mesh, fence.split, back).mesh), digestOf(paste(fence.mesh, fence.split, h).mesh));
  io::writeFileAtomic(dir.path() / "bad.json", R"({"format": "cutaway-repeat-handles", "version": 1, "path": [[0, 0, 0]], "vertical": [[0,0,0],[0,1,0]]})");
  EXPECT_THROW(loadHandles(dir.path() / "bad.json"), Error);
  EXPECT_THROW(loadHandles(dir.path() / "missing.json"), Error);
}

TEST(Paste, RefusesHandlesTooShortOrDegenerate) {
  const AnalyzedFence fence(5);
  try {
    paste(fence.mesh, fence.split, straight(0.3, fence.height()));
    FAIL() << "a path shorter than one element";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("shorter than one element"), std::string::npos) << e.what();
  }
  Handles one = straight(5, 3);
  one.path.resize(1);
  EXPECT_THROW(paste(fence.mesh, fence.split, one), Error);
  Handles flat = straight(5, 3);
  flat.verticalTo = flat.verticalFrom;
  EXPECT_THROW(paste(fence.mesh, fence.split, flat), Error);
  Handles upward = straight(5, 3);
  upward.path = {Vec3(0, 0, 0), Vec3(0, 4, 0)};  // no length along the ground
  EXPECT_THROW(paste(fence.mesh, fence.split, upward), Error);
  EXPECT_THROW(paste(geometry::Mesh{}, fence.split, straight(5, 3)), Error);
}

TEST(Paste, APointCloudWithoutAnalysisStretchesAsOnePiece) {
  const AnalyzedFence fence(4);
  const geometry::Mesh cloud = sampleSurface(fence.mesh, 20000, 3);
  EXPECT_NEAR(double(cloud.positions.size()), 20000, 400);
  const ElementSplit whole = wholeSource(cloud, Axis::X);
  const PasteResult r = paste(cloud, whole, straight(9.0, cloud.bounds().size().y()));
  EXPECT_EQ(r.repetitions, 1);
  EXPECT_EQ(r.mesh.positions.size(), cloud.positions.size());
  EXPECT_NEAR(r.mesh.bounds().size().x(), 9.0, 1e-6);
  EXPECT_NEAR(r.stretch, 9.0 / cloud.bounds().size().x() - 1, 1e-9);
}

// Along either axis nothing is mirrored: a closed source pasted whole keeps a positive volume.
TEST(Paste, NeitherAxisMirrorsTheSource) {
  for (Axis axis : {Axis::X, Axis::Y}) {
    geometry::Mesh source = geometry::makeTorus(1.0, 0.3, 48, 24);
    source.transform(Vec3(axis == Axis::X ? 3 : 1, axis == Axis::X ? 1 : 3, 0.5).asDiagonal(), Vec3::Zero());
    const PasteResult r = paste(source, wholeSource(source, axis), straight(8.0, 2.0));
    EXPECT_GT(geometry::signedVolume(r.mesh), 0.0) << (axis == Axis::X ? "x" : "y");
  }
}

// A point cloud's normals follow the whole map: stretched twice along the path, the plane
// v = u (normal (-1, 1, 0) / sqrt 2) becomes v = u / 2 (normal (-1, 2, 0) / sqrt 5).
TEST(Paste, PointCloudNormalsFollowTheStretch) {
  geometry::Mesh cloud;
  for (int i = 0; i <= 20; ++i)
    for (int k = 0; k <= 4; ++k) {
      cloud.positions.emplace_back(0.1 * i, 0.1 * i, 0.05 * k);
      cloud.normals.push_back(Vec3f(-1, 1, 0).normalized());
    }
  const ElementSplit whole = wholeSource(cloud, Axis::X);
  Handles h = straight(4.0, 2.0);  // the source is 2 long and 2 high: scale 1, stretch 2
  const PasteResult r = paste(cloud, whole, h);
  EXPECT_NEAR(r.stretch, 1.0, 1e-9);
  const Vec3 expected = Vec3(-1, 2, 0).normalized();
  ASSERT_EQ(r.mesh.normals.size(), r.mesh.positions.size());
  for (const Vec3f& n : r.mesh.normals) ASSERT_NEAR((n.cast<double>() - expected).norm(), 0.0, 1e-6) << n.transpose();
}
