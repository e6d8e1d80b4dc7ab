// The export scene: a plain region is one part sharing its surface; a cut region is one part
// per surface group in the group's color, its textured caps with UVs from their plane frames.

#include "cutaway/model/model_export.h"

#include <gtest/gtest.h>

#include "cutaway/error.h"
#include "cutaway/geometry/primitives.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/image.h"
#include "cutaway/io/mesh_io.h"
#include "fixtures/glb_check.h"
#include "fixtures/mesh_fixtures.h"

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

// A unit box whose triangles are in groups 0 (sides), 1 (none) and 2 (the top face, z = 0.5),
// as region "block" with a color per group and a 4 x 4 texture on the top.
Model texturedBlock(std::shared_ptr<const io::Image> image) {
  geometry::Mesh box = geometry::makeBox(Vec3(1, 1, 1));
  box.groups.assign(box.triangles.size(), 0);
  for (std::size_t t = 0; t < box.triangles.size(); ++t) {
    bool up = true;
    for (auto v : box.triangles[t]) up = up && box.positions[v].z() > 0.4;
    if (up) box.groups[t] = 2;
  }
  Model m;
  Region r;
  r.name = "block";
  r.surface = std::make_shared<const geometry::Mesh>(box);
  r.groupColors = {Color{1, 0, 0, 1}, Color{0, 1, 0, 1}, Color{0, 0, 1, 1}};
  r.groupTextures.push_back(GroupTexture{2, std::move(image), Vec3(0, 0, 0.5), Vec3::UnitX(), Vec3::UnitY(), Vec2(-0.5, -0.5), Vec2(0.5, 0.5)});
  m.add(r);
  Region ball;
  ball.name = "ball";
  ball.surface = std::make_shared<const geometry::Mesh>(geometry::makeUvSphere(0.2, 12, 6));
  m.add(ball);
  return m;
}

TEST(ModelExport, CutRegionsSplitByGroupWithColorsAndTexturedCaps) {
  auto image = std::make_shared<const io::Image>(4, 4);
  const Model m = texturedBlock(image);
  const geometry::Mesh& box = *m.region("block").surface;
  const ExportScene scene = exportScene(m);
  ASSERT_EQ(scene.parts.size(), 3u);  // group 1 has no triangles; then the ball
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
  EXPECT_EQ(cap.object, "block");
  EXPECT_EQ(scene.parts[2].object, "ball");
  const auto views = scene.meshParts();
  ASSERT_EQ(views.size(), 3u);
  EXPECT_EQ(views[1].texture, image.get());
  EXPECT_EQ(views[1].object, "block");
}

TEST(ModelExport, ARegionIsOneObjectWithAMaterialPerGroupAndItsCapTextureInGlbAndObj) {
  auto image = std::make_shared<io::Image>(4, 4);
  for (std::size_t i = 0; i < image->rgba.size(); ++i) image->rgba[i] = std::uint8_t(i * 7);
  const Model m = texturedBlock(image);
  fixtures::TempDir dir;
  // glb: a root node, a node per region; the block's mesh holds a primitive per group.
  exportModel(m, dir.path() / "block.glb");
  const fixtures::GlbSummary glb = fixtures::checkGlb(dir.path() / "block.glb");
  const auto& j = glb.json;
  ASSERT_EQ(j["scenes"][0]["nodes"].size(), 1u);
  const auto& root = j["nodes"][j["scenes"][0]["nodes"][0].get<std::size_t>()];
  EXPECT_EQ(root["name"], "block");
  ASSERT_EQ(root["children"].size(), 2u);
  const auto& blockNode = j["nodes"][root["children"][0].get<std::size_t>()];
  EXPECT_EQ(blockNode["name"], "block");
  EXPECT_EQ(j["meshes"][blockNode["mesh"].get<std::size_t>()]["primitives"].size(), 2u);
  EXPECT_EQ(j["nodes"][root["children"][1].get<std::size_t>()]["name"], "ball");
  ASSERT_EQ(j["images"].size(), 1u);
  EXPECT_EQ(glb.triangles, m.region("block").surface->triangleCount() + m.region("ball").surface->triangleCount());
  // OBJ: one object per region, a material per group, the cap's image beside it by map_Kd.
  exportModel(m, dir.path() / "block.obj");
  const std::string obj = io::readFile(dir.path() / "block.obj"), mtl = io::readFile(dir.path() / "block.mtl");
  std::size_t objects = 0;
  for (std::size_t at = obj.find("\no "); at != std::string::npos; at = obj.find("\no ", at + 1)) ++objects;
  EXPECT_EQ(objects, 2u) << obj.substr(0, 200);
  const std::size_t map = mtl.find("map_Kd ");
  ASSERT_NE(map, std::string::npos) << mtl;
  const std::string png = mtl.substr(map + 7, mtl.find('\n', map) - map - 7);
  const io::Image back = io::loadImage(dir.path() / png);
  EXPECT_EQ(back.rgba, image->rgba);
  // Read back, the texture coordinates are the ones exported (OBJ's v runs up; converted).
  const geometry::Mesh loaded = io::loadMesh(dir.path() / "block.obj");
  EXPECT_EQ(loaded.triangleCount(), glb.triangles);
  ASSERT_EQ(loaded.uvs.size(), loaded.positions.size());
  std::size_t onTop = 0;
  for (std::size_t v = 0; v < loaded.positions.size(); ++v) {
    const Vec3& p = loaded.positions[v];
    if (p.z() < 0.4 || loaded.uvs[v].isZero()) continue;
    ++onTop;
    EXPECT_NEAR(loaded.uvs[v].x(), p.x() + 0.5, 1e-6);
    EXPECT_NEAR(loaded.uvs[v].y(), 1.0 - (p.y() + 0.5), 1e-6);
  }
  EXPECT_EQ(onTop, 3u);  // the top's four corners but the one at uv (0, 0), skipped with the sides' uv-less vertices
}

}  // namespace
}  // namespace cutaway::model
