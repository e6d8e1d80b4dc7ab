// The one parser of cut settings: plane_cut parameters, the command line's planes and images.

#include "cutaway/cut/cut_settings.h"

#include <gtest/gtest.h>

#include "cutaway/error.h"
#include "cutaway/io/image.h"
#include "fixtures/mesh_fixtures.h"

namespace cutaway::cut {
namespace {

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CutSettings, ParamsRoundTrip) {
  CutSettings s;
  s.planes = {Plane{Vec3(0, 1, 0), -0.25}, Plane{Vec3(1, 0, 0), 0.5}};
  s.outer = "rind";
  s.inner = std::vector<std::string>{"seed"};
  s.fillInner = true;
  s.capColor = Color{0.1f, 0.2f, 0.3f, 1};
  s.capImages = {"x.png", "y.png", "z.png"};
  s.blend = ImageBlend::Paper;
  s.capGrid = 512;
  const CutSettings back = readCutSettings(cutParams(s));
  ASSERT_EQ(back.planes.size(), 2u);
  EXPECT_EQ(back.planes[1].normal, Vec3(1, 0, 0));
  EXPECT_EQ(back.planes[0].offset, -0.25);
  EXPECT_EQ(back.outer, "rind");
  EXPECT_EQ(*back.inner, std::vector<std::string>{"seed"});
  EXPECT_EQ(back.fillInner, std::optional<bool>(true));
  EXPECT_FLOAT_EQ(back.capColor->g, 0.2f);
  EXPECT_FALSE(back.wallColor.has_value());
  EXPECT_EQ((*back.capImages)[1], "y.png");
  EXPECT_EQ(back.blend, ImageBlend::Paper);
  EXPECT_EQ(back.capGrid, 512);
  // Unset settings stay unset: the operation's defaults apply.
  const CutSettings plain = readCutSettings({{"planes", {{0, 0, 1, 0}}}});
  EXPECT_FALSE(plain.inner || plain.fillInner || plain.capColor || plain.capImages);
  EXPECT_EQ(plain.capGrid, 256);
}

TEST(CutSettings, BadParametersAreNamed) {
  EXPECT_NE(messageOf([] { readCutSettings({{"planes", nlohmann::json::array()}}); }).find("'planes'"), std::string::npos);
  EXPECT_NE(messageOf([] { readCutSettings({{"planes", {{0, 0, 1}}}}); }).find("'planes[0]'"), std::string::npos);
  EXPECT_NE(messageOf([] { readCutSettings({{"planes", {{0, 0, 1, 0}, {0, 0, 0, 1}}}}); }).find("'planes[1]' has a zero normal"), std::string::npos);
  EXPECT_NE(messageOf([] { readCutSettings({{"planes", {{0, 0, 1, 0}}}, {"inner", "seed"}}); }).find("'inner'"), std::string::npos);
  EXPECT_NE(messageOf([] { readCutSettings({{"planes", {{0, 0, 1, 0}}}, {"cap_images", {"a", "b"}}}); }).find("'cap_images'"), std::string::npos);
  EXPECT_NE(messageOf([] { readCutSettings({{"planes", {{0, 0, 1, 0}}}, {"cap_blend", "tent"}}); }).find("'cap_blend'"), std::string::npos);
  EXPECT_NE(messageOf([] { readCutSettings({{"planes", {{0, 0, 1, 0}}}, {"cap_grid", 0}}); }).find("'cap_grid'"), std::string::npos);
}

TEST(CutSettings, CommandLinePlanesAndImages) {
  const Plane p = parsePlane("0.5,-1,2e-1,3", "--plane '0.5,-1,2e-1,3'");
  EXPECT_EQ(p.normal, Vec3(0.5, -1, 0.2));
  EXPECT_EQ(p.offset, 3.0);
  EXPECT_NE(messageOf([] { parsePlane("1,x,0,0", "--plane 'a'"); }).find("'x' is not a number"), std::string::npos);
  EXPECT_NE(messageOf([] { parsePlane("1,inf,0,0", "--plane 'a'"); }).find("not finite"), std::string::npos);
  EXPECT_NE(messageOf([] { parsePlane("1,0,0", "--plane 'a'"); }).find("four numbers"), std::string::npos);
  EXPECT_NE(messageOf([] { parsePlane("0,0,0,1", "--plane 'a'"); }).find("zero normal"), std::string::npos);
  const auto images = parseImageList("a.png,b.png,c.png", "--images");
  EXPECT_EQ(images[2], "c.png");
  EXPECT_NE(messageOf([] { parseImageList("a.png,b.png", "--images"); }).find("--images needs three files"), std::string::npos);
}

TEST(CutSettings, PlanesThatMissAreNamed) {
  const std::vector<Vec3> points{Vec3(-1, -1, -1), Vec3(1, 1, 1)};
  EXPECT_NO_THROW(requirePlaneCuts(Plane{Vec3(0, 1, 0), 0}, points, "plane 1", "ball.ply"));
  EXPECT_NE(messageOf([&] { requirePlaneCuts(Plane{Vec3(0, 1, 0), -5}, points, "plane 1", "ball.ply"); }).find("misses ball.ply: it removes nothing"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { requirePlaneCuts(Plane{Vec3(0, 1, 0), 5}, points, "plane 1", "ball.ply"); }).find("removes everything"), std::string::npos);
}

TEST(CutSettings, OptionsLoadTheImagesFromTheDocumentFolder) {
  fixtures::TempDir dir;
  io::Image img(4, 2);
  for (const char* n : {"x.png", "y.png", "z.png"}) io::savePng(dir / n, img);
  CutSettings s;
  s.planes = {Plane{}};
  s.capImages = {"x.png", "y.png", "z.png"};
  s.capGrid = 64;
  const ModelCutOptions o = modelCutOptions(s, dir.path());
  ASSERT_TRUE(o.images);
  EXPECT_EQ(o.images->x.width, 4);
  EXPECT_EQ(o.capGrid, 64);
  s.capImages = {"x.png", "missing.png", "z.png"};
  EXPECT_NE(messageOf([&] { modelCutOptions(s, dir.path()); }).find("missing.png"), std::string::npos);
}

}  // namespace
}  // namespace cutaway::cut
