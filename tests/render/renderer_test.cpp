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

TEST(Renderer, DeactivatedPartsShowBrokenSilhouettes) {
  // The visible part is a small ball; the whole (ghost) solid is a larger one around it.
  model::Model m = sphereModel(Color{0.9f, 0.5f, 0.3f, 1});
  model::Model withGhost;
  model::Region r = m.regions()[0];
  r.surface = std::make_shared<const geometry::Mesh>(geometry::makeUvSphere(0.5, 48, 24));
  r.derived.set(std::make_shared<const model::GhostSurface>(model::GhostSurface{geometry::makeUvSphere(1.0, 64, 32)}));
  withGhost.add(r);
  geometry::Camera cam = geometry::Camera::framing(Vec3(-1, -1, -1), Vec3(1, 1, 1), 0, 0, 240, 240);
  auto darkOnRing = [&](const io::Image& img) {
    // Pixels near the ghost's outline (radius ~ 1 in world, well outside the visible ball).
    const Vec3 c = cam.project(Vec3(0, 0, 0)), e = cam.project(Vec3(1, 0, 0));
    const double radius = e.x() - c.x();
    int dark = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const double d = std::hypot(x + 0.5 - c.x(), y + 0.5 - c.y());
        if (std::abs(d - radius) < 3 && luminance(img.pixel(x, y)) < 120) ++dark;
      }
    return dark;
  };
  const int dashed = darkOnRing(render::renderHeadless(withGhost, cam));
  model::Model noGhost;
  r.derived.reset<model::GhostSurface>();
  noGhost.add(r);
  const int plain = darkOnRing(render::renderHeadless(noGhost, cam));
  EXPECT_GT(dashed, 40) << "broken lines along the hidden outline";
  EXPECT_LT(plain, 5);
  // Broken, not solid: a good share of the ring stays background.
  const Vec3 c = cam.project(Vec3(0, 0, 0)), e = cam.project(Vec3(1, 0, 0));
  EXPECT_LT(dashed, int(2 * M_PI * (e.x() - c.x()) * 6 * 0.8));
}

TEST(Renderer, GroupTexturesAreDrawn) {
  // A box whose top face (group 1) carries a pure blue texture mapped over the face.
  geometry::Mesh box = geometry::makeBox(Vec3(1, 1, 1));
  box.groups.assign(box.triangles.size(), 0);
  for (std::size_t t = 0; t < box.triangles.size(); ++t) {
    bool top = true;
    for (auto v : box.triangles[t]) top = top && box.positions[v].y() > 0.49;
    if (top) box.groups[t] = 1;
  }
  auto blue = std::make_shared<io::Image>(2, 2);
  for (int i = 0; i < 4; ++i) blue->rgba[std::size_t(4 * i + 2)] = 255, blue->rgba[std::size_t(4 * i + 3)] = 255;
  model::Model m;
  model::Region r;
  r.name = "box";
  r.material.color = Color{0.9f, 0.9f, 0.2f, 1};
  r.surface = std::make_shared<const geometry::Mesh>(box);
  r.groupTextures.push_back(model::GroupTexture{1, blue, Vec3(0, 0.5, 0), Vec3::UnitX(), Vec3::UnitZ(), Vec2(-0.5, -0.5), Vec2(0.5, 0.5)});
  m.add(r);
  geometry::Camera cam = geometry::Camera::framing(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5), 0, 90, 64, 64);  // from the top
  io::Image img = render::renderHeadless(m, cam);
  const auto* c = img.pixel(32, 32);
  EXPECT_GT(c[2], c[0] + 60) << "the top face shows the blue texture, not the yellow material";
}
