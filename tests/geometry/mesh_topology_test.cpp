#include "cutaway/geometry/mesh_topology.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fixtures/mesh_fixtures.h"

using namespace cutaway;
using namespace cutaway::geometry;

TEST(MeshTopology, UvSphereIsWatertightGenus0WithAccurateVolume) {
  const double r = 1.7;
  Mesh m = makeUvSphere(r, 128, 64);
  auto t = analyzeTopology(m);
  EXPECT_TRUE(t.watertight());
  EXPECT_TRUE(t.manifold());
  EXPECT_TRUE(t.oriented());
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.eulerCharacteristic, 2);
  EXPECT_EQ(t.genus(), 0);
  const double exact = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(signedVolume(m), exact, 0.005 * exact);
  EXPECT_NEAR(surfaceArea(m), 4 * M_PI * r * r, 0.005 * 4 * M_PI * r * r);
}

TEST(MeshTopology, TorusHasGenus1) {
  Mesh m = fixtures::standardTorus();
  auto t = analyzeTopology(m);
  EXPECT_TRUE(t.watertight());
  EXPECT_TRUE(t.oriented());
  EXPECT_EQ(t.eulerCharacteristic, 0);
  EXPECT_EQ(t.genus(), 1);
  const double exact = 2 * M_PI * M_PI * 1.0 * 0.35 * 0.35;
  EXPECT_NEAR(signedVolume(m), exact, 0.01 * exact);
}

TEST(MeshTopology, TwoDisjointTorusesAddGenusAndComponents) {
  Mesh a = fixtures::standardTorus();
  Mesh b = fixtures::standardTorus();
  b.transform(Mat3::Identity(), Vec3(5, 0, 0));
  a.append(b);
  auto t = analyzeTopology(a);
  EXPECT_EQ(t.components, 2u);
  EXPECT_EQ(t.genus(), 2);
}

TEST(MeshTopology, RemovingATriangleOpensTheSurface) {
  Mesh m = fixtures::unitCube();
  m.triangles.pop_back();
  auto t = analyzeTopology(m);
  EXPECT_FALSE(t.watertight());
  EXPECT_EQ(t.boundaryEdges, 3u);
  EXPECT_EQ(t.genus(), -1);
}

TEST(MeshTopology, FlippedTriangleIsMisoriented) {
  Mesh m = fixtures::unitCube();
  std::swap(m.triangles[0][1], m.triangles[0][2]);
  auto t = analyzeTopology(m);
  EXPECT_TRUE(t.watertight());
  EXPECT_FALSE(t.oriented());
  EXPECT_EQ(t.misorientedEdges, 3u);
}

TEST(MeshTopology, InsideOutMeshHasNegativeVolume) {
  Mesh m = fixtures::unitCube();
  for (auto& tri : m.triangles) std::swap(tri[1], tri[2]);
  EXPECT_NEAR(signedVolume(m), -1.0, 1e-12);
  EXPECT_TRUE(analyzeTopology(m).oriented());
}

TEST(MeshTopology, TwoCubesSharingAVertexAreNotVertexManifold) {
  Mesh a = fixtures::unitCube();
  Mesh b = fixtures::unitCube();
  b.transform(Mat3::Identity(), Vec3(1, 1, 1));
  a.append(b);
  Mesh w = weldVertices(a);  // the corner (0.5, 0.5, 0.5) becomes one vertex
  EXPECT_EQ(w.vertexCount(), 15u);
  auto t = analyzeTopology(w);
  EXPECT_EQ(t.nonManifoldVertices, 1u);
  EXPECT_FALSE(t.manifold());
}

TEST(MeshTopology, NonManifoldEdgeIsCounted) {
  Mesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1)};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  auto t = analyzeTopology(m);
  EXPECT_EQ(t.nonManifoldEdges, 1u);
  EXPECT_FALSE(t.watertight());
}

TEST(MeshTopology, WeldMergesDuplicatedCornersOfTriangleSoup) {
  Mesh cube = fixtures::unitCube();
  Mesh soup;
  for (const auto& t : cube.triangles) {
    auto b = std::uint32_t(soup.positions.size());
    for (auto v : t) soup.positions.push_back(cube.positions[v]);
    soup.triangles.push_back({b, b + 1, b + 2});
  }
  EXPECT_FALSE(analyzeTopology(soup).watertight());
  Mesh w = weldVertices(soup);
  EXPECT_EQ(w.vertexCount(), 8u);
  EXPECT_EQ(analyzeTopology(w).genus(), 0);
}

TEST(MeshTopology, ComponentsLabelEachTriangle) {
  Mesh a = fixtures::unitCube();
  Mesh b = fixtures::unitCube();
  b.transform(Mat3::Identity(), Vec3(3, 0, 0));
  a.append(b);
  std::size_t n = 0;
  auto comp = triangleComponents(a, &n);
  EXPECT_EQ(n, 2u);
  EXPECT_EQ(comp.front(), comp[11]);
  EXPECT_NE(comp.front(), comp.back());
}

TEST(MeshTopology, ComponentVolumesTellShellsFromCavities) {
  // A ball of radius 1 with a cavity of radius 0.5: the cavity's wall faces inward.
  Mesh ball = makeUvSphere(1.0, 64, 32), cavity = makeUvSphere(0.5, 48, 24);
  for (auto& t : cavity.triangles) std::swap(t[1], t[2]);
  const double outer = signedVolume(ball), inner = signedVolume(cavity);
  ball.append(cavity);
  const std::vector<double> v = componentVolumes(ball);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(v[0], outer, 1e-12);
  EXPECT_NEAR(v[1], inner, 1e-12);
  EXPECT_NEAR(inner, -4.0 / 3.0 * M_PI * 0.125, 0.01);  // a polyhedron a little inside the sphere
  // Far from the origin the volumes stay what they are.
  ball.transform(Mat3::Identity(), Vec3(1e6, -2e6, 3e6));
  const std::vector<double> far = componentVolumes(ball);
  EXPECT_NEAR(far[0], outer, 1e-6);
  EXPECT_NEAR(far[1], inner, 1e-6);
}

TEST(MeshTopology, WindingNumberSeparatesInsideFromOutside) {
  Mesh torus = fixtures::standardTorus();
  EXPECT_NEAR(windingNumber(torus, Vec3(1.0, 0, 0)), 1.0, 1e-9);   // in the tube
  EXPECT_NEAR(windingNumber(torus, Vec3(0, 0, 0)), 0.0, 1e-9);     // in the hole
  EXPECT_NEAR(windingNumber(torus, Vec3(5, 1, 0)), 0.0, 1e-9);
  EXPECT_NEAR(windingNumber(torus, Vec3(1.34, 0, 0)), 1.0, 1e-6);  // just inside the outer wall
}
