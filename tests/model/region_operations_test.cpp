#include <gtest/gtest.h>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/io/mesh_io.h"
#include "cutaway/model/operation.h"
#include "fixtures/mesh_fixtures.h"
#include "fixtures/operation_fixtures.h"

using namespace cutaway;
using namespace cutaway::model;

namespace {
using fixtures::op;
}  // namespace

TEST(RegionOperations, PrimitivesAreClosedRegions) {
  Model m;
  applyOperation(m, op("add_primitive", {{"shape", "torus"}}));
  applyOperation(m, op("add_primitive", {{"shape", "box"}, {"size", {1, 2, 3}}}));
  applyOperation(m, op("add_primitive", {{"shape", "cylinder"}}));
  applyOperation(m, op("add_primitive", {{"shape", "sphere"}}));
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(geometry::analyzeTopology(*m.region("torus").surface).genus(), 1);
  EXPECT_NEAR(geometry::signedVolume(*m.region("box").surface), 6.0, 1e-12);
  EXPECT_NE(m.region("torus").material.color, m.region("box").material.color);
}

TEST(RegionOperations, TransformMovesAndRotates) {
  Model m;
  applyOperation(m, op("add_primitive", {{"shape", "box"}, {"size", {2, 1, 1}}, {"name", "b"}}));
  applyOperation(m, op("transform_region", {{"region", "b"}, {"rotate_deg", {0, 0, 90}}, {"translate", {5, 0, 0}}, {"scale", 2}}));
  auto box = m.region("b").surface->bounds();
  EXPECT_NEAR(box.lo.x(), 4.0, 1e-9);
  EXPECT_NEAR(box.hi.x(), 6.0, 1e-9);
  EXPECT_NEAR(box.hi.y(), 2.0, 1e-9);
  EXPECT_NEAR(geometry::signedVolume(*m.region("b").surface), 16.0, 1e-9);
}

TEST(RegionOperations, FlagsRenameRemove) {
  Model m;
  applyOperation(m, op("add_primitive", {{"shape", "sphere"}, {"name", "s"}}));
  applyOperation(m, op("set_flags", {{"region", "s"}, {"visible", false}, {"deactivated", true}}));
  EXPECT_FALSE(m.region("s").visible);
  EXPECT_TRUE(m.region("s").deactivated);
  applyOperation(m, op("rename_region", {{"region", "s"}, {"name", "t"}}));
  EXPECT_TRUE(m.find("t").has_value());
  applyOperation(m, op("remove_region", {{"region", "t"}}));
  EXPECT_TRUE(m.empty());
}

TEST(RegionOperations, BadParametersNameTheParameterAndChangeNothing) {
  Model m;
  applyOperation(m, op("add_primitive", {{"shape", "sphere"}, {"name", "s"}}));
  const auto before = m.digest();
  auto expectError = [&](const Operation& o, const std::string& needle) {
    try {
      applyOperation(m, o);
      FAIL() << o.type;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_EQ(m.digest(), before);
  };
  expectError(op("add_primitive", {{"shape", "cone"}}), "shape");
  expectError(op("add_primitive", {{"shape", "sphere"}, {"radius", "big"}}), "radius");
  expectError(op("add_primitive", {{"shape", "torus"}, {"major_radius", 1}, {"minor_radius", 2}}), "minor_radius");
  expectError(op("set_material", {{"region", "s"}, {"color", {2, 0, 0}}}), "color");
  expectError(op("transform_region", {{"region", "s"}, {"translate", {0, nullptr, 0}}}), "translate");
  expectError(op("set_flags", {{"region", "x"}}), "'x'");
  expectError(op("add_primitive", {{"shape", "sphere"}, {"name", "s"}}), "already exists");
  expectError(op("rename_region", {{"region", "s"}, {"name", " "}}), "'name'");
}

TEST(RegionOperations, ImportMeshResolvesRelativePathsAndChecksDigest) {
  fixtures::TempDir dir;
  geometry::Mesh torus = fixtures::standardTorus();
  io::saveMesh(dir / "ring.ply", {io::MeshPart{"ring", &torus, Color{}}});
  Model m;
  applyOperation(m, op("import_mesh", {{"path", "ring.ply"}}), OperationContext{dir.path()});
  EXPECT_EQ(m.region("ring").surface->triangleCount(), torus.triangleCount());
  Model n;
  EXPECT_THROW(applyOperation(n, op("import_mesh", {{"path", "ring.ply"}, {"digest", "0000000000000000"}}), OperationContext{dir.path()}),
               Error);
  EXPECT_THROW(applyOperation(n, op("import_mesh", {{"path", "missing.obj"}}), OperationContext{dir.path()}), Error);
  EXPECT_TRUE(n.empty());
}
