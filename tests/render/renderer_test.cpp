#include "cutaway/render/renderer.h"

#include <gtest/gtest.h>

#include "cutaway/geometry/primitives.h"

using namespace cutaway;

namespace {
model::Model sphereModel(Color c) {
  model::Model m;
  model::Region r;
  r.name = "ball";
  r.material.color = c;
  r.surface = std::make_shared<const geometry::Mesh>(geometry::makeUvSphere(1.0, 64, 32));
  m.add(r);
  return m;
}
int luminance(const std::uint8_t* p) { return (p[0] * 3 + p[1] * 6 + p[2]) / 10; }
}  // namespace

TEST(Renderer, HeadlessSphereIsDrawnWithSilhouette) {
  model::Model m = sphereModel(Color{0.9f, 0.2f, 0.2f, 1});
  geometry::Camera cam = geometry::Camera::framing(Vec3(-1, -1, -1), Vec3(1, 1, 1), 0, 0, 200, 160);
  io::Image img = render::renderHeadless(m, cam);
  ASSERT_EQ(img.width, 200);
  ASSERT_EQ(img.height, 160);
  const auto* center = img.pixel(100, 80);
  const auto* corner = img.pixel(2, 2);
  EXPECT_GT(center[0], center[1] + 60) << "the sphere's red is drawn at the center";
  EXPECT_NEAR(corner[0], corner[2], 30) << "the corner shows the grey-blue background";
  // Walking right from the center we leave the sphere through a dark silhouette line.
  int darkest = 255;
  for (int x = 100; x < 200; ++x) darkest = std::min(darkest, luminance(img.pixel(x, 80)));
  EXPECT_LT(darkest, 60);
  render::RenderOptions noLines;
  noLines.silhouettes = false;
  io::Image plain = render::renderHeadless(m, cam, noLines);
  int darkestPlain = 255;
  for (int x = 100; x < 200; ++x) darkestPlain = std::min(darkestPlain, luminance(plain.pixel(x, 80)));
  EXPECT_GT(darkestPlain, darkest + 20);
}

TEST(Renderer, HiddenRegionsAreNotDrawn) {
  model::Model m = sphereModel(Color{0.9f, 0.2f, 0.2f, 1});
  geometry::Camera cam = geometry::Camera::framing(Vec3(-1, -1, -1), Vec3(1, 1, 1), 0, 0, 64, 64);
  model::Model hidden;
  model::Region r = m.regions()[0];
  r.visible = false;
  hidden.add(r);
  io::Image a = render::renderHeadless(hidden, cam);
  const auto* c = a.pixel(32, 32);
  EXPECT_NEAR(c[0], c[2], 30);
}
