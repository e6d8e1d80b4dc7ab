// Meshes as signed distance volumes: distances near the surface, inside by winding numbers,
// meshes with holes and overlapping parts, bad input.

#include "cutaway/volume/mesh_to_volume.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/volume/surface_extraction.h"
#include "fixtures/mesh_fixtures.h"

using namespace cutaway;
using volume::ScalarGrid;
using volume::VoxelizeOptions;

TEST(MeshToVolume, SphereDistancesAreExactNearTheSurface) {
  const geometry::Mesh sphere = fixtures::unitSphere();
  VoxelizeOptions o;
  o.resolution = 64;
  volume::VoxelizeReport report;
  const ScalarGrid g = volume::meshToVolume(sphere, o, &report);
  const double h = g.transform().voxelSize;
  EXPECT_EQ(report.disagreeingVoxels, 0u);
  const double band = o.band * h;
  std::size_t checked = 0;
  for (int k = 0; k < g.dims().z(); ++k)
    for (int j = 0; j < g.dims().y(); ++j)
      for (int i = 0; i < g.dims().x(); ++i) {
        const Vec3 x = g.transform().toWorld(Vec3(i, j, k));
        const double exact = x.norm() - 1.0;
        const float v = g.get(i, j, k);
        if (std::abs(exact) < band - 0.01) {
          // The 96x48 sphere's facets lie within 0.003 of the unit sphere.
          ASSERT_NEAR(v, exact, 0.004) << x.transpose();
          ++checked;
        } else if (std::abs(exact) > band + 0.01) {
          ASSERT_EQ(v < 0, exact < 0) << x.transpose();
          ASSERT_NEAR(std::abs(v), band, 1e-5);
        }
      }
  EXPECT_GT(checked, 10000u);
  const double volume = std::abs(geometry::signedVolume(volume::extractSurface(g)));
  EXPECT_NEAR(volume, 4.0 / 3.0 * M_PI, 0.01 * 4.0 / 3.0 * M_PI);
}

TEST(MeshToVolume, SmallHoleStillGivesTheSolid) {
  geometry::Mesh closed = fixtures::unitSphere();
  VoxelizeOptions o;
  o.resolution = 48;
  const ScalarGrid reference = volume::meshToVolume(closed, o);
  // Remove a patch of triangles (a hole of a few voxels).
  geometry::Mesh open = closed;
  std::vector<Tri> kept;
  for (const auto& t : open.triangles) {
    const Vec3 c = (open.positions[t[0]] + open.positions[t[1]] + open.positions[t[2]]) / 3.0;
    if ((c - Vec3(0.6, 0.6, 0.52).normalized()).norm() > 0.12) kept.push_back(t);
  }
  ASSERT_LT(kept.size(), open.triangles.size() - 10);
  open.triangles = kept;
  volume::VoxelizeReport report;
  const ScalarGrid g = volume::meshToVolume(open, o, &report);
  EXPECT_GT(report.disagreeingVoxels, 0u);  // the rays through the hole
  // Voxels may change side only in the hole itself (where the surface is missing).
  const Vec3 hole = Vec3(0.6, 0.6, 0.52).normalized();
  const double h = g.transform().voxelSize;
  std::size_t differ = 0, inside = 0;
  for (int k = 0; k < g.dims().z(); ++k)
    for (int j = 0; j < g.dims().y(); ++j)
      for (int i = 0; i < g.dims().x(); ++i) {
        inside += reference.get(i, j, k) < 0;
        if ((reference.get(i, j, k) < 0) == (g.get(i, j, k) < 0)) continue;
        ++differ;
        EXPECT_LT((g.transform().toWorld(Vec3(i, j, k)) - hole).norm(), 0.12 + 2 * h);
      }
  EXPECT_LT(differ, inside / 1000) << "of " << inside << " inside voxels";
}

TEST(MeshToVolume, OverlappingPartsGiveTheirUnion) {
  geometry::Mesh a = geometry::makeBox(Vec3(1, 1, 1));
  geometry::Mesh b = geometry::makeBox(Vec3(1, 1, 1));
  b.transform(Mat3::Identity(), Vec3(0.5, 0.25, 0.1));
  a.append(b);
  VoxelizeOptions o;
  o.resolution = 64;
  const ScalarGrid g = volume::meshToVolume(a, o);
  const double vol = std::abs(geometry::signedVolume(volume::extractSurface(g)));
  const double unionVolume = 2.0 - 0.5 * 0.75 * 0.9;
  EXPECT_NEAR(vol, unionVolume, 0.02 * unionVolume);
  EXPECT_LT(g.sample(Vec3(0.25, 0.3, 0.2)), 0);  // inside both
}

TEST(MeshToVolume, BadInputIsNamed) {
  EXPECT_THROW(volume::meshToVolume(geometry::Mesh{}), Error);
  VoxelizeOptions o;
  o.resolution = 8;
  try {
    volume::meshToVolume(fixtures::unitCube(), o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos);
  }
  geometry::Mesh flat;
  flat.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  flat.triangles = {{0, 1, 2}};
  EXPECT_THROW(volume::meshToVolume(flat), Error);
  geometry::Mesh nan = fixtures::unitCube();
  nan.positions[0].x() = std::nan("");
  EXPECT_THROW(volume::meshToVolume(nan), Error);
}
