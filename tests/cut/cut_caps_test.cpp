// The caps of a dragged plane (PlaneCutter::cutCaps): computed from the triangles touching the
// planes only, they are the full cut's cap triangles bit for bit, for planes that move, turn
// far (a new index), pass exactly through vertices, and come two or three at a time.

#include <gtest/gtest.h>

#include <algorithm>
#include <span>
#include <vector>

#include "cutaway/cut/plane_cut.h"
#include "cutaway/error.h"
#include "cutaway/geometry/primitives.h"
#include "fixtures/organ_model.h"

using namespace cutaway;

namespace {

struct CapTriangle {
  Vec3 a, b, c;
  std::uint32_t group;
};

std::vector<CapTriangle> capTrianglesOf(const geometry::Mesh& m) {
  std::vector<CapTriangle> out;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    if (m.groups[t] >= cut::kGroupCap)
      out.push_back({m.positions[m.triangles[t][0]], m.positions[m.triangles[t][1]], m.positions[m.triangles[t][2]], m.groups[t]});
  return out;
}

double areaOf(const std::vector<CapTriangle>& tris) {
  double a = 0;
  for (const auto& t : tris) a += 0.5 * (t.b - t.a).cross(t.c - t.a).norm();
  return a;
}

// The caps of cutCaps equal those of cut: same triangles in the same order, same figures.
void expectCapsOfFullCut(const cut::PlaneCutter& cutter, const std::vector<cut::Plane>& planes, cut::CapsResult& caps) {
  const cut::CutResult full = cutter.cut(planes);
  cutter.cutCaps(planes, caps);
  const auto expected = capTrianglesOf(full.solid);
  const auto got = capTrianglesOf(caps.caps);
  ASSERT_EQ(got.size(), expected.size());
  ASSERT_GT(expected.size(), 0u);
  for (std::size_t k = 0; k < got.size(); ++k) {
    ASSERT_EQ(got[k].a, expected[k].a) << "triangle " << k;
    ASSERT_EQ(got[k].b, expected[k].b) << "triangle " << k;
    ASSERT_EQ(got[k].c, expected[k].c) << "triangle " << k;
    ASSERT_EQ(got[k].group, expected[k].group) << "triangle " << k;
  }
  EXPECT_NEAR(areaOf(got), areaOf(expected), 1e-9);
  EXPECT_EQ(caps.stats.loops, full.stats.loops);
  EXPECT_EQ(caps.stats.holes, full.stats.holes);
  EXPECT_EQ(caps.stats.capTriangles, full.stats.capTriangles);
  EXPECT_EQ(caps.stats.intersectionPoints, full.stats.intersectionPoints);
  EXPECT_EQ(caps.caps.positions.size(), [&] {  // only the caps' vertices are kept
    std::vector<char> used(caps.caps.positions.size(), 0);
    for (const auto& t : caps.caps.triangles)
      for (auto v : t) used[v] = 1;
    return std::size_t(std::count(used.begin(), used.end(), 1));
  }());
}

}  // namespace

TEST(CutCaps, ADraggedPlaneThroughAnOrganWithVesselsGetsTheFullCutsCaps) {
  const auto organ = fixtures::scaledOrgan(0);
  const cut::PlaneCutter cutter(organ.outer, organ.vessels);
  cut::CapsResult caps;
  for (int step = 0; step < 12; ++step) {
    const double d = -0.5 + 0.09 * step;
    expectCapsOfFullCut(cutter, {cut::Plane{Vec3(0.1, 0.2, 1.0), d}}, caps);
    EXPECT_GT(caps.stats.holes, 0u) << "the plane at " << d << " crosses vessels";
    // The work follows what crosses the plane: a small part of the mesh.
    EXPECT_LT(caps.candidateTriangles, organ.triangles() / 5) << d;
    EXPECT_LE(caps.touchedTriangles, caps.candidateTriangles);
  }
  // Turned far: a new index along the new normal, and the caps still agree.
  expectCapsOfFullCut(cutter, {cut::Plane{Vec3(1.0, -0.3, 0.2), 0.05}}, caps);
  EXPECT_LT(caps.candidateTriangles, organ.triangles() / 5);
  // Back to the first direction, turned slightly (within its index's reach), and with the
  // normal against the index's axis (the mirrored plane, the other side removed).
  expectCapsOfFullCut(cutter, {cut::Plane{Vec3(0.1, 0.2, 1.0), 0.1}}, caps);
  expectCapsOfFullCut(cutter, {cut::Plane{Vec3(0.12, 0.21, 1.0), 0.1}}, caps);
  expectCapsOfFullCut(cutter, {cut::Plane{Vec3(-0.1, -0.2, -1.0), 0.1}}, caps);
  // More directions than indexes: the oldest index is replaced, and a direction seen before
  // is indexed again when it comes back.
  for (const Vec3& n : {Vec3(0, 1, 0), Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(1, 0, 1)}) {
    expectCapsOfFullCut(cutter, {cut::Plane{n, 0.03}}, caps);
    EXPECT_LT(caps.candidateTriangles, organ.triangles() / 5) << n.transpose();
  }
  // Near the ends of the index's range: the plane grazes the body.
  const geometry::Box3 box = organ.outer.bounds();
  expectCapsOfFullCut(cutter, {cut::Plane{Vec3(0, 0, 1), -(box.hi.z() - 0.02)}}, caps);
  expectCapsOfFullCut(cutter, {cut::Plane{Vec3(0, 0, -1), box.lo.z() + 0.02}}, caps);
}

TEST(CutCaps, PlanesThroughVerticesAndSeveralPlanesAgreeWithTheFullCut) {
  // The UV sphere has a ring of vertices on y = 0 and the torus is cut through its hole.
  const geometry::Mesh sphere = geometry::makeUvSphere(1.0, 32, 16);
  const std::vector<geometry::Mesh> inner{geometry::makeUvSphere(0.4, 16, 8)};
  const cut::PlaneCutter cutter(sphere, inner);
  cut::CapsResult caps;
  expectCapsOfFullCut(cutter, {cut::Plane{Vec3(0, 1, 0), 0}}, caps);
  expectCapsOfFullCut(cutter, {cut::Plane{Vec3(0, 1, 0), 0}, cut::Plane{Vec3(1, 0, 0), 0.1}}, caps);
  expectCapsOfFullCut(cutter, {cut::Plane{Vec3(1, 0, 0), 0}, cut::Plane{Vec3(0, 1, 0), 0}, cut::Plane{Vec3(0, 0, 1), 0}}, caps);
  EXPECT_EQ(caps.caps.groups.back(), cut::kGroupCap + 2);  // the octant's third cap
  // An octant whose corner (0.5, 0.1, 0.1) is in the material: the three caps meet there at a
  // point the cut adds.
  const std::vector<cut::Plane> corner{cut::Plane{Vec3(1, 0, 0), -0.5}, cut::Plane{Vec3(0, 1, 0), -0.1}, cut::Plane{Vec3(0, 0, 1), -0.1}};
  expectCapsOfFullCut(cutter, corner, caps);
  EXPECT_EQ(std::count_if(caps.caps.positions.begin(), caps.caps.positions.end(),
                          [](const Vec3& p) { return (p - Vec3(0.5, 0.1, 0.1)).norm() < 1e-12; }),
            1);

  // Long slivers along the axis (a tall cylinder's sides span the whole index, which then
  // widens its buckets): still exact.
  const cut::PlaneCutter tall(geometry::makeCylinder(0.2, 50.0, 64), {});
  expectCapsOfFullCut(tall, {cut::Plane{Vec3(0, 1, 0.05), 0.3}}, caps);
  EXPECT_EQ(caps.stats.loops, 1u);

  const cut::PlaneCutter torus(geometry::makeTorus(1.0, 0.35, 48, 24), {});
  expectCapsOfFullCut(torus, {cut::Plane{Vec3(0, 0, 1), 0.05}}, caps);
  EXPECT_EQ(caps.stats.loops, 2u);  // a torus cut across its ring: two discs
}

TEST(CutCaps, BadPlanesThrowAsTheFullCutDoes) {
  const cut::PlaneCutter cutter(geometry::makeUvSphere(1.0, 16, 8), {});
  cut::CapsResult caps;
  EXPECT_THROW(cutter.cutCaps({}, caps), Error);
  const std::vector<cut::Plane> zero{cut::Plane{Vec3(0, 0, 0), 0}};
  EXPECT_THROW(cutter.cutCaps(zero, caps), Error);
  const std::vector<cut::Plane> four(4, cut::Plane{Vec3(0, 0, 1), 0});
  EXPECT_THROW(cutter.cutCaps(four, caps), Error);
  // A plane that misses the mesh: no caps, nothing touched.
  const std::vector<cut::Plane> miss{cut::Plane{Vec3(0, 0, 1), -5}};
  cutter.cutCaps(miss, caps);
  EXPECT_TRUE(caps.caps.triangles.empty());
  EXPECT_EQ(caps.touchedTriangles, 0u);
}
