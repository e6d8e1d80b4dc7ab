#include "cutaway/cut/plane_cut.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "fixtures/mesh_fixtures.h"
#include "fixtures/organ_model.h"

using namespace cutaway;
using namespace cutaway::cut;
using geometry::Mesh;

namespace {

void expectClosedSolid(const Mesh& m, const std::string& what) {
  auto t = geometry::analyzeTopology(m);
  EXPECT_TRUE(t.watertight()) << what << ": " << t.boundaryEdges << " boundary, " << t.nonManifoldEdges << " non-manifold edges";
  EXPECT_TRUE(t.oriented()) << what << ": " << t.misorientedEdges << " misoriented edges";
  EXPECT_EQ(t.nonManifoldEdges, 0u) << what;
  EXPECT_GT(geometry::signedVolume(m), 0.0) << what;
}

double capArea(const Mesh& m, std::uint32_t group = kGroupCap) {
  double a = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    if (m.groups[t] == group) {
      const auto& tri = m.triangles[t];
      a += 0.5 * (m.positions[tri[1]] - m.positions[tri[0]]).cross(m.positions[tri[2]] - m.positions[tri[0]]).norm();
    }
  return a;
}

Plane horizontal(double h) { return Plane{Vec3(0, 0, 1), -h}; }  // removes z > h

// Area of the regular polygon a faceted sphere ring has, to compare caps at vertex rings.
}  // namespace

TEST(PlaneCut, SphereCapAreaAndVolumeMatchTheSphericalCap) {
  const double R = 1.0;
  Mesh sphere = geometry::makeUvSphere(R, 256, 128);
  for (double h : {0.0, 0.37, -0.61, 0.9}) {
    // The UV sphere's poles are on y; cut across y with n = +y so the kept part is y <= h.
    CutResult r = cutMeshes(sphere, {}, {Plane{Vec3(0, 1, 0), -h}});
    expectClosedSolid(r.solid, "sphere h=" + std::to_string(h));
    const double area = M_PI * (R * R - h * h);
    EXPECT_NEAR(capArea(r.solid), area, 0.005 * area) << h;
    // Kept part y <= h: the sphere minus the cap of height R - h above the plane.
    const double capH = R - h;
    const double keptVolume = 4.0 / 3.0 * M_PI * R * R * R - M_PI * capH * capH * (3 * R - capH) / 3.0;
    EXPECT_NEAR(geometry::signedVolume(r.solid), keptVolume, 0.005 * keptVolume) << h;
    EXPECT_EQ(r.stats.loops, 1u);
    EXPECT_EQ(r.stats.holes, 0u);
  }
}

TEST(PlaneCut, TorusThroughItsAxisGivesTwoLoops) {
  Mesh torus = fixtures::standardTorus();  // axis is y
  CutResult r = cutMeshes(torus, {}, {Plane{Vec3(1, 0, 0), 0.0}});
  expectClosedSolid(r.solid, "torus through axis");
  EXPECT_EQ(r.stats.loops, 2u);
  EXPECT_EQ(r.stats.holes, 0u);
  EXPECT_EQ(geometry::analyzeTopology(r.solid).components, 1u);  // a U shape
}

TEST(PlaneCut, TorusAcrossGivesOneLoopWithOneHole) {
  Mesh torus = fixtures::standardTorus();
  CutResult r = cutMeshes(torus, {}, {Plane{Vec3(0, 1, 0), -0.1}});
  expectClosedSolid(r.solid, "torus across");
  EXPECT_EQ(r.stats.loops, 2u);
  EXPECT_EQ(r.stats.holes, 1u);
  EXPECT_EQ(geometry::analyzeTopology(r.solid).genus(), 1);
}

TEST(PlaneCut, InnerSphereMakesAHoleAndFillInnerCapsIt) {
  Mesh outer = geometry::makeUvSphere(1.0, 96, 48);
  Mesh inner = geometry::makeUvSphere(0.4, 64, 32);
  CutOptions fill;
  fill.fillInner = true;
  CutResult r = cutMeshes(outer, {inner}, {Plane{Vec3(0, 1, 0), 0.0}}, fill);
  expectClosedSolid(r.solid, "hollow");
  EXPECT_EQ(r.stats.loops, 2u);
  EXPECT_EQ(r.stats.holes, 1u);
  EXPECT_NEAR(capArea(r.solid), M_PI * (1.0 - 0.16), 0.01);
  ASSERT_EQ(r.inner.size(), 1u);
  expectClosedSolid(r.inner[0], "filled inner");
  EXPECT_NEAR(capArea(r.inner[0]), M_PI * 0.16, 0.005);
  const double vOuter = geometry::signedVolume(cutAndCap(outer, Plane{Vec3(0, 1, 0), 0.0}));
  EXPECT_NEAR(geometry::signedVolume(r.solid) + geometry::signedVolume(r.inner[0]), vOuter, 1e-9 * vOuter);
}

TEST(PlaneCut, IslandInsideAHole) {
  Mesh outer = geometry::makeUvSphere(1.0, 96, 48);
  Mesh cavity = geometry::makeUvSphere(0.6, 64, 32);
  Mesh seed = geometry::makeUvSphere(0.25, 48, 24);
  CutResult r = cutMeshes(outer, {cavity, seed}, {Plane{Vec3(0, 1, 0), 0.05}});
  expectClosedSolid(r.solid, "island");
  EXPECT_EQ(r.stats.loops, 3u);
  EXPECT_EQ(r.stats.holes, 1u);
  const double ring = [](double R, double h) { return M_PI * (R * R - h * h); }(1.0, 0.05);
  const double hole = M_PI * (0.36 - 0.0025), island = M_PI * (0.0625 - 0.0025);
  EXPECT_NEAR(capArea(r.solid), ring - hole + island, 0.01);
}

TEST(PlaneCut, InnerThatThePlaneMissesStaysWhole) {
  Mesh outer = geometry::makeUvSphere(1.0, 64, 32);
  Mesh low = geometry::makeUvSphere(0.2, 32, 16);
  low.transform(Mat3::Identity(), Vec3(0, -0.6, 0));
  Mesh high = geometry::makeUvSphere(0.2, 32, 16);
  high.transform(Mat3::Identity(), Vec3(0, 0.6, 0));
  CutResult r = cutMeshes(outer, {low, high}, {Plane{Vec3(0, 1, 0), 0.0}});
  expectClosedSolid(r.solid, "missed inners");
  EXPECT_EQ(r.stats.loops, 1u);
  EXPECT_EQ(geometry::analyzeTopology(r.solid).components, 2u);  // the body and the cavity wall
  const double expected = geometry::signedVolume(cutAndCap(outer, Plane{Vec3(0, 1, 0), 0.0})) - geometry::signedVolume(low);
  EXPECT_NEAR(geometry::signedVolume(r.solid), expected, 1e-9);
}

TEST(PlaneCut, PlaneThroughVerticesAndCoincidentFaces) {
  Mesh cube = fixtures::unitCube();  // corners at +-0.5
  // Through a face: nothing is removed, the cube is unchanged.
  CutResult top = cutMeshes(cube, {}, {horizontal(0.5)});
  expectClosedSolid(top.solid, "coincident top face");
  EXPECT_NEAR(geometry::signedVolume(top.solid), 1.0, 1e-12);
  // Through the bottom face, keeping below: nothing of substance is left.
  CutResult bottom = cutMeshes(cube, {}, {horizontal(-0.5)});
  EXPECT_LT(bottom.solid.triangleCount(), 3u);
  // Through a diagonal plane that contains four vertices.
  CutResult diag = cutMeshes(cube, {}, {Plane{Vec3(1, 1, 0), 0.0}});
  expectClosedSolid(diag.solid, "diagonal");
  EXPECT_NEAR(geometry::signedVolume(diag.solid), 0.5, 1e-12);
  EXPECT_NEAR(capArea(diag.solid), std::sqrt(2.0), 1e-12);
  EXPECT_LE(diag.stats.intersectionPoints, 2u);  // only where the top and bottom face diagonals cross
  // Through the vertex rings of a UV sphere (the equator is a ring of vertices).
  Mesh sphere = geometry::makeUvSphere(1.0, 64, 32);
  CutResult eq = cutMeshes(sphere, {}, {Plane{Vec3(0, 1, 0), 0.0}});
  expectClosedSolid(eq.solid, "equator");
  EXPECT_EQ(eq.stats.intersectionPoints, 0u);
}

TEST(PlaneCut, TangentPlaneAndPlaneThatMisses) {
  Mesh sphere = geometry::makeUvSphere(1.0, 64, 32);
  CutResult tangent = cutMeshes(sphere, {}, {Plane{Vec3(0, 1, 0), -1.0}});  // touches the pole vertex
  expectClosedSolid(tangent.solid, "tangent");
  EXPECT_EQ(tangent.solid.triangleCount(), sphere.triangleCount());
  EXPECT_EQ(tangent.stats.loops, 0u);
  CutResult all = cutMeshes(sphere, {}, {Plane{Vec3(0, 1, 0), 5.0}});  // removes everything
  EXPECT_TRUE(all.solid.empty());
}

TEST(PlaneCut, RepeatedCutsOnThePreviousResult) {
  Mesh m = fixtures::lumpyBlob(3);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 6; ++i) {
    Plane p{Vec3(u(rng), u(rng), u(rng)), 0.3 + 0.2 * u(rng)};
    Mesh next = cutAndCap(m, p);
    if (next.empty()) break;
    expectClosedSolid(next, "repeat " + std::to_string(i));
    EXPECT_LE(geometry::signedVolume(next), geometry::signedVolume(m) + 1e-12);
    m = std::move(next);
  }
}

TEST(PlaneCut, WedgeAndOctantWithSeveralPlanes) {
  // The removed region is the intersection of the planes' positive sides: one octant here.
  Mesh sphere = geometry::makeUvSphere(1.0, 128, 64);
  CutResult octant = cutMeshes(sphere, {}, {Plane{Vec3(1, 0, 0), 0}, Plane{Vec3(0, 1, 0), 0}, Plane{Vec3(0, 0, 1), 0}});
  expectClosedSolid(octant.solid, "octant");
  const double ball = geometry::signedVolume(sphere);
  EXPECT_NEAR(geometry::signedVolume(octant.solid), 7.0 / 8.0 * ball, 0.002 * ball);
  // Each plane's cap is a quarter disc, the face of the removed octant.
  for (std::uint32_t p = 0; p < 3; ++p) EXPECT_NEAR(capArea(octant.solid, kGroupCap + p), M_PI / 4, 0.01) << p;
  // A wedge of two oblique planes through an off-center axis, with an inner cavity.
  Mesh cavity = geometry::makeUvSphere(0.5, 64, 32);
  std::vector<Plane> wedge{Plane{Vec3(1, 0, 0.4), -0.1}, Plane{Vec3(-0.3, 0, 1), -0.05}};
  CutResult w = cutMeshes(sphere, {cavity}, wedge);
  expectClosedSolid(w.solid, "wedge");
  // Volume check by sampling: the removed wedge of the shell.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  int inside = 0, samples = 200000;
  for (int i = 0; i < samples; ++i) {
    Vec3 p(u(rng), u(rng), u(rng));
    const double r = p.norm();
    const bool removed = wedge[0].normal.dot(p) + wedge[0].offset > 0 && wedge[1].normal.dot(p) + wedge[1].offset > 0;
    if (r <= 1.0 && r > 0.5 && !removed) ++inside;
  }
  const double sampled = 8.0 * inside / samples;
  EXPECT_NEAR(geometry::signedVolume(w.solid), sampled, 0.02 * sampled);
  EXPECT_THROW(cutMeshes(sphere, {}, {}), Error);
  EXPECT_THROW(cutMeshes(sphere, {}, std::vector<Plane>(4, Plane{})), Error);
}

TEST(PlaneCut, SeveralRandomPlanesStayWatertight) {
  Mesh outer = fixtures::lumpyBlob(5, 48);
  std::vector<Mesh> vessels = fixtures::vesselTree(9);
  PlaneCutter cutter(outer, vessels);
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 60; ++i) {
    std::vector<Plane> planes;
    for (int k = 0; k < 2 + i % 2; ++k) planes.push_back(Plane{Vec3(u(rng), u(rng), u(rng)), 0.4 * u(rng)});
    CutResult r = cutter.cut(planes);
    if (r.solid.empty()) continue;
    expectClosedSolid(r.solid, "planes " + std::to_string(i));
    EXPECT_LE(geometry::signedVolume(r.solid), geometry::signedVolume(outer) + 1e-9);
  }
}

TEST(PlaneCut, ReusedResultEqualsAFreshCut) {
  // One CutResult and one cutter reused over cuts of 1 to 3 planes, with and without filled
  // inner solids (so the number of inner solids changes): every cut equals a fresh cutter's.
  Mesh outer = fixtures::lumpyBlob(4, 40);
  std::vector<Mesh> vessels = fixtures::vesselTree(5);
  const PlaneCutter reused(outer, vessels);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  CutResult r;
  for (int i = 0; i < 60; ++i) {
    std::vector<Plane> planes;
    for (int k = 0; k <= i % 3; ++k) planes.push_back(Plane{Vec3(u(rng), u(rng), u(rng) + 2 * (k == 0)), 0.3 * u(rng)});
    CutOptions options;
    options.fillInner = i % 2 == 1;
    const CutResult fresh = PlaneCutter(outer, vessels).cut(planes, options);
    reused.cut(planes, options, r);
    ASSERT_EQ(r.solid.positions, fresh.solid.positions) << "cut " << i;
    ASSERT_EQ(r.solid.triangles, fresh.solid.triangles) << "cut " << i;
    ASSERT_EQ(r.solid.groups, fresh.solid.groups) << "cut " << i;
    EXPECT_TRUE(r.solid.normals.empty() && r.solid.colors.empty());
    ASSERT_EQ(r.innerIndex, fresh.innerIndex) << "cut " << i;
    for (std::size_t k = 0; k < r.inner.size(); ++k) ASSERT_EQ(r.inner[k].triangles, fresh.inner[k].triangles) << "cut " << i;
    EXPECT_EQ(r.stats.loops, fresh.stats.loops);
    EXPECT_EQ(r.stats.capTriangles, fresh.stats.capTriangles);
    EXPECT_EQ(r.frames.size(), planes.size());
    r.solid.computeNormals();  // what a caller does; the next cut must not keep them
  }
}

TEST(PlaneCut, RandomPlanesThroughOrganModelsStayWatertightAndConserveVolume) {
  for (unsigned model = 0; model < 3; ++model) {
    Mesh outer = fixtures::lumpyBlob(model + 1, 48);
    std::vector<Mesh> vessels = fixtures::vesselTree(model + 7);
    PlaneCutter cutter(outer, vessels);
    std::mt19937 rng(100 + model);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 100; ++i) {
      Vec3 n(u(rng), u(rng), u(rng));
      if (n.norm() < 0.1) continue;
      Plane plane{n, 0.5 * u(rng) * n.norm()};
      CutResult r = cutter.cut({plane});
      if (r.solid.empty()) continue;
      expectClosedSolid(r.solid, "model " + std::to_string(model) + " plane " + std::to_string(i));
      double expected = geometry::signedVolume(cutAndCap(outer, plane));
      for (const auto& v : vessels) {
        Mesh part = cutAndCap(v, plane);
        if (!part.empty()) expected -= geometry::signedVolume(part);
      }
      ASSERT_NEAR(geometry::signedVolume(r.solid), expected, 1e-6 * std::abs(expected)) << "model " << model << " plane " << i;
    }
  }
}

TEST(PlaneCut, BadInputIsRejectedWithTheMeshNamed) {
  Mesh open = fixtures::unitCube();
  open.triangles.pop_back();
  try {
    PlaneCutter(open, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("outer mesh is not closed"), std::string::npos) << e.what();
  }
  Mesh outer = geometry::makeUvSphere(1.0, 32, 16);
  Mesh outside = geometry::makeUvSphere(0.2, 16, 8);
  outside.transform(Mat3::Identity(), Vec3(3, 0, 0));
  EXPECT_THROW(PlaneCutter(outer, {outside}), Error);
  Mesh nan = outer;
  nan.positions[3].x() = std::nan("");
  EXPECT_THROW(PlaneCutter(nan, {}), Error);
  PlaneCutter ok(outer, {});
  EXPECT_THROW(ok.cut({Plane{Vec3(0, 0, 0), 1}}), Error);
  EXPECT_THROW(ok.cut({Plane{Vec3(0, std::nan(""), 1), 0}}), Error);
}
