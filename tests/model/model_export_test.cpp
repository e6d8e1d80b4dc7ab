// The export scene: a plain region is one part sharing its surface; a cut region is one part
// per surface group in the group's color, its textured caps with UVs from their plane frames.

#include "cutaway/model/model_export.h"

#include <gtest/gtest.h>

#include "cutaway/error.h"
#include "cutaway/geometry/primitives.h"

namespace cutaway::model {
namespace {

TEST(ModelExport, PlainRegionsAreOnePartSharingTheirSurface) {
  Model m;
  Region r;
  r.name = "ball";
  r.material.color = Color{0.2f, 0.4f, 0.6f, 1};
  r.surface = std::make_shared<const geometry::Mesh>(geometry::makeUvSphere(1.0, 16, 8));
  m.add(r);
  Region hidden = r;
  hidden.name = "hidden";
  hidden.visible = false;
  m.add(hidden);
  const ExportScene scene = exportScene(m);
  ASSERT_EQ(scene.parts.size(), 1u);
  EXPECT_EQ(scene.parts[0].name, "ball");
  EXPECT_EQ(scene.parts[0].mesh.get(), m.region("ball").surface.get());
  EXPECT_FLOAT_EQ(scene.parts[0].color.b, 0.6f);
  EXPECT_EQ(scene.parts[0].texture, nullptr);
  EXPECT_THROW(exportModel(Model{}, "nothing.glb"), Error);
}

TEST(ModelExport, CutRegionsSplitByGroupWithColorsAndTexturedCaps) {
  // A unit box whose triangles are in groups 0 (sides), 1 (none) and 2 (the top face, z = 0.5).
  geometry::Mesh box = geometry::makeBox(Vec3(1, 1, 1));
  box.groups.assign(box.triangles.size(), 0);
  std::size_t top = 0;
  for (std::size_t t = 0; t < box.triangles.size(); ++t) {
    bool up = true;
    for (auto v : box.triangles[t]) up = up && box.positions[v].z() > 0.4;
    if (up) box.groups[t] = 2, ++top;
  }
  ASSERT_EQ(top, 2u);
  Model m;
  Region r;
  r.name = "block";
  r.surface = std::make_shared<const geometry::Mesh>(box);
  r.groupColors = {Color{1, 0, 0, 1}, Color{0, 1, 0, 1}, Color{0, 0, 1, 1}};
  auto image = std::make_shared<const io::Image>(4, 4);
  r.groupTextures.push_back(GroupTexture{2, image, Vec3(0, 0, 0.5), Vec3::UnitX(), Vec3::UnitY(), Vec2(-0.5, -0.5), Vec2(0.5, 0.5)});
  m.add(r);
  const ExportScene scene = exportScene(m);
  ASSERT_EQ(scene.parts.size(), 2u);  // group 1 has no triangles
  EXPECT_EQ(scene.parts[0].name, "block");
  EXPECT_EQ(scene.parts[0].mesh->triangleCount(), box.triangleCount() - 2);
  EXPECT_FLOAT_EQ(scene.parts[0].color.r, 1.0f);
  EXPECT_EQ(scene.parts[0].texture, nullptr);
  const auto& cap = scene.parts[1];
  EXPECT_EQ(cap.name, "block-2");
  EXPECT_FLOAT_EQ(cap.color.b, 1.0f);
  EXPECT_EQ(cap.texture, image);
  ASSERT_EQ(cap.mesh->uvs.size(), cap.mesh->positions.size());
  for (std::size_t v = 0; v < cap.mesh->positions.size(); ++v) {
    const Vec3& p = cap.mesh->positions[v];
    // The corners of the top face map to the corners of the texture, v flipped.
    EXPECT_FLOAT_EQ(cap.mesh->uvs[v].x(), float(p.x() + 0.5));
    EXPECT_FLOAT_EQ(cap.mesh->uvs[v].y(), float(1.0 - (p.y() + 0.5)));
  }
  const auto views = scene.meshParts();
  ASSERT_EQ(views.size(), 2u);
  EXPECT_EQ(views[1].texture, image.get());
}

}  // namespace
}  // namespace cutaway::model
