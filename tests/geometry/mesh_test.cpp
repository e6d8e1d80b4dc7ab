#include "cutaway/geometry/mesh.h"

#include <gtest/gtest.h>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "fixtures/mesh_fixtures.h"

using namespace cutaway;
using namespace cutaway::geometry;

TEST(Mesh, AppendOffsetsIndicesAndFillsAttributes) {
  Mesh a = fixtures::unitCube();
  a.setColor(Color{1, 0, 0, 1});
  Mesh b = fixtures::unitCube();
  b.colors.clear();
  b.transform(Mat3::Identity(), Vec3(2, 0, 0));
  a.append(b);
  EXPECT_EQ(a.vertexCount(), 16u);
  EXPECT_EQ(a.triangleCount(), 24u);
  EXPECT_EQ(a.colors.size(), 16u);
  EXPECT_EQ(a.colors[15], Color{});
  EXPECT_NO_THROW(a.validate());
  EXPECT_NEAR(signedVolume(a), 2.0, 1e-12);
}

TEST(Mesh, MirrorTransformKeepsOrientationOutward) {
  Mesh m = fixtures::unitCube();
  Mat3 mirror = Mat3::Identity();
  mirror(0, 0) = -1;
  m.transform(mirror, Vec3::Zero());
  EXPECT_NEAR(signedVolume(m), 1.0, 1e-12);
}

TEST(Mesh, BoundsAndValidate) {
  Mesh m = makeBox(Vec3(2, 4, 6));
  Box3 b = m.bounds();
  EXPECT_EQ(b.lo, Vec3(-1, -2, -3));
  EXPECT_EQ(b.hi, Vec3(1, 2, 3));
  m.triangles.push_back({0, 1, 99});
  EXPECT_THROW(m.validate(), Error);
  Mesh n = fixtures::unitCube();
  n.positions[0].x() = std::nan("");
  EXPECT_THROW(n.validate(), Error);
  Mesh c = fixtures::unitCube();
  c.colors.resize(3);
  EXPECT_THROW(c.validate(), Error);
}

TEST(Mesh, ClearAttributesLeavesPositionsAndTriangles) {
  Mesh m = fixtures::unitCube();
  m.computeNormals();
  m.setColor(Color{1, 0, 0, 1});
  m.uvs.assign(m.vertexCount(), Eigen::Vector2f(0.5f, 0.5f));
  m.groups.assign(m.triangleCount(), 1);
  m.groupNames = {"a", "b"};
  const Mesh original = m;
  const std::size_t normalCapacity = m.normals.capacity();

  Mesh kept = m;
  kept.clearAttributes(KeepGroups::Yes);
  EXPECT_EQ(kept.positions, original.positions);
  EXPECT_EQ(kept.triangles, original.triangles);
  EXPECT_EQ(kept.groups, original.groups);
  EXPECT_TRUE(kept.normals.empty() && kept.colors.empty() && kept.uvs.empty() && kept.groupNames.empty());
  EXPECT_NO_THROW(kept.validate());

  m.clearAttributes();
  EXPECT_EQ(m.positions, original.positions);
  EXPECT_EQ(m.triangles, original.triangles);
  EXPECT_TRUE(m.normals.empty() && m.colors.empty() && m.uvs.empty() && m.groups.empty() && m.groupNames.empty());
  EXPECT_EQ(m.normals.capacity(), normalCapacity);  // buffers kept for reuse
  EXPECT_NO_THROW(m.validate());
  Mesh plain;
  plain.positions = original.positions;
  plain.triangles = original.triangles;
  EXPECT_EQ(m, plain);
}
