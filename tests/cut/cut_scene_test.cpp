#include "cutaway/cut/cut_scene.h"

#include <gtest/gtest.h>

#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/geometry/primitives.h"
#include "cutaway/io/mesh_io.h"
#include "fixtures/mesh_fixtures.h"

using namespace cutaway;
using namespace cutaway::cut;

TEST(CutScene, SplitsTheSolidAndTexturesTheCaps) {
  geometry::Mesh outer = geometry::makeUvSphere(1.0, 64, 32);
  geometry::Mesh inner = geometry::makeUvSphere(0.4, 32, 16);
  CutOptions fill;
  fill.fillInner = true;
  CutResult r = cutMeshes(outer, {inner}, {Plane{Vec3(0, 1, 0), 0.1}}, fill);
  CutScene scene = buildCutScene(r);
  std::size_t triangles = 0;
  bool sawCap = false;
  for (const auto& p : scene.parts) {
    if (p.name == "cap") {
      sawCap = true;
      ASSERT_TRUE(p.textured);
      ASSERT_EQ(p.mesh.uvs.size(), p.mesh.positions.size());
      for (const auto& uv : p.mesh.uvs) {
        EXPECT_GE(uv.x(), -1e-6);
        EXPECT_LE(uv.x(), 1 + 1e-6);
      }
    }
    if (p.name.rfind("inner-1", 0) != 0) triangles += p.mesh.triangleCount();
  }
  EXPECT_TRUE(sawCap);
  EXPECT_EQ(triangles, r.solid.triangleCount());
  ASSERT_EQ(scene.capTextures.size(), 1u);
  fixtures::TempDir dir;
  io::saveGlb(dir / "cut.glb", scene.meshParts());
  geometry::Mesh back = io::loadMesh(dir / "cut.glb");
  EXPECT_EQ(back.triangleCount(), r.solid.triangleCount() + r.inner[0].triangleCount());
}
