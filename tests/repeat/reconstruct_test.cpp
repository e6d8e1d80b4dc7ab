// Poisson reconstruction of point clouds (issue 15: a pasted cloud with normals becomes a
// surface): a sampled solid comes back closed, with its volume and shape; a pasted row of
// boxes comes back as one closed surface per box; bad clouds are refused by name.

#include <gtest/gtest.h>

#include <cmath>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/geometry/primitives.h"
#include "cutaway/repeat/paste.h"
#include "cutaway/repeat/reconstruct.h"
#include "cutaway/repeat/source.h"

using namespace cutaway;
using namespace cutaway::repeat;

TEST(Reconstruct, ASampledBallComesBackClosedWithItsVolume) {
  if (!poissonAvailable()) GTEST_SKIP() << "built with CUTAWAY_WITH_POISSON=OFF";
  const geometry::Mesh ball = geometry::makeUvSphere(1.0, 64, 32);
  const geometry::Mesh cloud = sampleSurface(ball, 3000, 3);
  ASSERT_EQ(cloud.normals.size(), cloud.positions.size());
  ReconstructReport report;
  const geometry::Mesh surface = reconstructSurface(cloud, {}, &report);
  EXPECT_EQ(report.points, cloud.positions.size());
  EXPECT_GT(report.spacing, 0.01);
  EXPECT_LT(report.spacing, 0.1);
  EXPECT_EQ(report.triangles, surface.triangles.size());
  const geometry::MeshTopology t = geometry::analyzeTopology(surface);
  EXPECT_TRUE(t.watertight());
  EXPECT_EQ(t.components, 1u);
  EXPECT_NEAR(geometry::signedVolume(surface), 4.0 / 3.0 * M_PI, 0.05 * 4.0 / 3.0 * M_PI);  // outward normals: positive
  for (const Vec3& p : surface.positions) EXPECT_NEAR(p.norm(), 1.0, 0.05);
}

TEST(Reconstruct, APastedCloudOfBoxesBecomesOneClosedSurfacePerBox) {
  if (!poissonAvailable()) GTEST_SKIP() << "built with CUTAWAY_WITH_POISSON=OFF";
  // Two separate cubes of side 0.6, one a unit apart: a row of repeated elements.
  geometry::Mesh row;
  for (int i = 0; i < 2; ++i) {
    geometry::Mesh box = geometry::makeBox(Vec3::Constant(0.6));
    const int base = int(row.positions.size());
    for (const Vec3& p : box.positions) row.positions.push_back(p + Vec3(i + 0.3, 0.3, 0));
    for (const auto& t : box.triangles) row.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  const geometry::Mesh cloud = sampleSurface(row, 4000, 5);
  ElementSplit split = wholeSource(cloud, Axis::X);
  split.start = 0, split.end = 2, split.elements = 2, split.wavelengthPixels = 100;
  Handles h;
  h.path = {Vec3(0, 0, 0), Vec3(4, 0, 0)};  // twice as long at the same scale: four boxes
  h.verticalFrom = Vec3(0, 0, 0);
  h.verticalTo = Vec3(0, 0.6, 0);
  const PasteResult pasted = paste(cloud, split, h);
  ASSERT_EQ(pasted.repetitions, 4);
  ASSERT_EQ(pasted.mesh.normals.size(), pasted.mesh.positions.size());
  const geometry::Mesh surface = reconstructSurface(pasted.mesh);
  const geometry::MeshTopology t = geometry::analyzeTopology(surface);
  EXPECT_TRUE(t.watertight());
  EXPECT_EQ(t.components, 4u);
  EXPECT_NEAR(geometry::signedVolume(surface), 4 * 0.216, 0.15 * 4 * 0.216);  // Poisson rounds the corners
  // Run again, CGAL's refinement may place its points a little differently (it orders by
  // memory address): the same closed surfaces, about the same mesh.
  const geometry::Mesh again = reconstructSurface(pasted.mesh);
  EXPECT_EQ(geometry::analyzeTopology(again).components, 4u);
  EXPECT_NEAR(geometry::signedVolume(again), geometry::signedVolume(surface), 0.05 * geometry::signedVolume(surface));
}

TEST(Reconstruct, AHollowBallKeepsItsCavity) {
  if (!poissonAvailable()) GTEST_SKIP() << "built with CUTAWAY_WITH_POISSON=OFF";
  // A ball of radius 1 with a cavity of radius 0.6: the inner sphere's normals point into the
  // cavity, so its reconstructed shell must face inward (the solid's volume, not the sum).
  geometry::Mesh hollow = geometry::makeUvSphere(1.0, 48, 24);
  geometry::Mesh inner = geometry::makeUvSphere(0.6, 32, 16);
  const int base = int(hollow.positions.size());
  for (const Vec3& p : inner.positions) hollow.positions.push_back(p);
  for (const auto& t : inner.triangles) hollow.triangles.push_back({t[0] + base, t[2] + base, t[1] + base});  // turned inward
  const geometry::Mesh surface = reconstructSurface(sampleSurface(hollow, 5000, 2));
  const geometry::MeshTopology t = geometry::analyzeTopology(surface);
  EXPECT_TRUE(t.watertight());
  EXPECT_EQ(t.components, 2u);
  const double solid = 4.0 / 3.0 * M_PI * (1.0 - 0.216);
  EXPECT_NEAR(geometry::signedVolume(surface), solid, 0.08 * solid);
}

TEST(Reconstruct, RefusesWhatIsNotAnOrientedCloud) {
  if (!poissonAvailable()) GTEST_SKIP() << "built with CUTAWAY_WITH_POISSON=OFF";
  const geometry::Mesh ball = geometry::makeUvSphere(1.0, 16, 8);
  EXPECT_THROW(reconstructSurface(ball), Error);  // triangles
  geometry::Mesh cloud = sampleSurface(ball, 500, 1);
  geometry::Mesh few = cloud;
  few.positions.resize(5);
  few.normals.resize(5);
  EXPECT_THROW(reconstructSurface(few), Error);
  geometry::Mesh bare = cloud;
  bare.normals.clear();
  try {
    reconstructSurface(bare);
    FAIL() << "a cloud without normals was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("normal"), std::string::npos) << e.what();
  }
  geometry::Mesh nan = cloud;
  nan.positions[7].x() = NAN;
  EXPECT_THROW(reconstructSurface(nan), Error);
  geometry::Mesh zero = cloud;
  zero.normals[3] = Vec3f::Zero();
  EXPECT_THROW(reconstructSurface(zero), Error);
  ReconstructOptions bad;
  bad.angle = 120;
  EXPECT_THROW(reconstructSurface(cloud, bad), Error);
}

TEST(Reconstruct, ABuildWithoutItSaysSo) {
  if (poissonAvailable()) GTEST_SKIP() << "this build has the Poisson reconstruction";
  geometry::Mesh cloud;
  cloud.positions.assign(20, Vec3(0, 0, 0));
  try {
    reconstructSurface(cloud);
    FAIL() << "reconstructSurface returned in a build without it";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Unsupported);
    EXPECT_NE(std::string(e.what()).find("CUTAWAY_WITH_POISSON"), std::string::npos) << e.what();
  }
}
