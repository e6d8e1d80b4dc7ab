#include "cutaway/geometry/primitives.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"

using namespace cutaway;
using namespace cutaway::geometry;

TEST(Primitives, BoxVolumeAndGenus) {
  Mesh m = makeBox(Vec3(2, 3, 4));
  EXPECT_NEAR(signedVolume(m), 24.0, 1e-12);
  EXPECT_NEAR(surfaceArea(m), 2 * (6 + 8 + 12), 1e-12);
  EXPECT_EQ(analyzeTopology(m).genus(), 0);
}

TEST(Primitives, CylinderIsClosedAndOutward) {
  Mesh m = makeCylinder(0.5, 2.0, 256);
  auto t = analyzeTopology(m);
  EXPECT_EQ(t.genus(), 0);
  const double exact = M_PI * 0.25 * 2.0;
  EXPECT_NEAR(signedVolume(m), exact, 0.002 * exact);
}

TEST(Primitives, NormalsPointOutward) {
  Mesh m = makeUvSphere(1.0, 32, 16);
  ASSERT_EQ(m.normals.size(), m.positions.size());
  for (std::size_t i = 0; i < m.positions.size(); ++i) EXPECT_GT(m.normals[i].cast<double>().dot(m.positions[i]), 0.9);
}

TEST(Primitives, RejectBadParameters) {
  EXPECT_THROW(makeUvSphere(-1.0), Error);
  EXPECT_THROW(makeUvSphere(std::nan("")), Error);
  EXPECT_THROW(makeUvSphere(1.0, 2, 8), Error);
  EXPECT_THROW(makeTorus(0.3, 0.5), Error);
  EXPECT_THROW(makeBox(Vec3(1, 0, 1)), Error);
}
