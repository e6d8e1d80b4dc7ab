#include "cutaway/render/renderer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "cutaway/cut/model_cut.h"
#include "cutaway/geometry/primitives.h"
#include "cutaway/model/document.h"
#include "cutaway/model/model_export.h"
#include "cutaway/model/operation.h"
#include "cutaway/model/particles.h"
#include "cutaway/volume/color_grid.h"
#include "fixtures/mesh_fixtures.h"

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

namespace {
// A solid texture over [-1.1, 1.1]^3 (voxel 0.05): red where x < 0, blue where x >= 0, white
// beyond the grid.
std::shared_ptr<const volume::SolidTexture> redBlueTexture() {
  auto t = std::make_shared<volume::SolidTexture>();
  const int n = 44;
  t->grid = volume::ColorGrid(volume::Index3(n, n, n), volume::packColor(Color{1, 1, 1, 1}),
                              volume::GridTransform{Vec3::Constant(-1.075), 0.05});
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        t->grid.set(i, j, k, volume::packColor(t->grid.transform().toWorld(Vec3(i, j, k)).x() < 0 ? Color{1, 0, 0, 1} : Color{0, 0, 1, 1}));
  return t;
}

// The unit sphere cut open by the plane z = 0 (the half z > 0 removed), seen from +z: the cap
// faces the camera.
model::Model cutSphere(Color c) {
  model::Model m = sphereModel(c);
  model::applyOperation(m, model::Operation{"plane_cut", {}, std::nullopt, {{"planes", {{0, 0, 1, 0}}}}});
  return m;
}

// A particle set of one-point (dab) and two-point (stroke) examples.
model::ParticleSet particles(const std::vector<std::pair<Vec3, int>>& placed, const Color& color, double softness = 0) {
  model::ParticleSet s;
  s.shapes.push_back({{Vec3::Zero()}, 0.3, softness});
  s.shapes.push_back({{Vec3(-0.3, 0, 0), Vec3(0.3, 0, 0)}, 0.2, softness});
  for (const auto& [at, example] : placed) {
    model::Particle p;
    p.position = at;
    p.color = color;
    p.example = std::uint32_t(example);
    s.particles.push_back(p);
  }
  return s;
}

const std::uint8_t* pixelAt(const io::Image& img, const geometry::Camera& cam, const Vec3& world) {
  const Vec3 s = cam.project(world);
  return img.pixel(int(s.x()), int(s.y()));
}
}  // namespace

TEST(Renderer, AGlbWithTexturedCapsRendersAsItWasWritten) {
  // #11 item 7: a cut sphere whose cap carries a red/blue texture, exported as glb and read back
  // (import_mesh, and cutaway render's loader): the cap draws textured, as the model did.
  model::Model m = cutSphere(Color{0.3f, 0.8f, 0.3f, 1});
  auto halves = std::make_shared<io::Image>(8, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      std::uint8_t* p = halves->pixel(x, y);
      p[0] = x < 4 ? 255 : 0, p[2] = x < 4 ? 0 : 255, p[3] = 255;
    }
  model::Region& r = m.region("ball");
  ASSERT_GE(r.groupColors.size(), 3u);
  r.groupTextures = {model::GroupTexture{2, halves, Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), Vec2(-1, -1), Vec2(1, 1)}};
  fixtures::TempDir dir;
  model::exportModel(m, dir / "cut.glb");
  model::Model back;
  model::applyOperation(back, model::Operation{"import_mesh", {}, std::nullopt, {{"path", (dir / "cut.glb").string()}}});
  const model::Region& b = back.regions()[0];
  ASSERT_EQ(b.groupTextures.size(), 1u);
  EXPECT_TRUE(b.groupTextures[0].meshUvs);
  EXPECT_EQ(b.groupTextures[0].image->rgba, halves->rgba) << "the embedded PNG decodes to the same pixels";
  const geometry::Camera cam = geometry::Camera::framing(Vec3(-1, -1, -1), Vec3(1, 1, 1), 0, 0, 96, 96);  // from +z: the cap faces it
  const io::Image a = render::renderHeadless(m, cam), c = render::renderHeadless(back, cam);
  for (const Vec3& at : {Vec3(-0.5, 0, 0), Vec3(0.5, 0, 0)}) {
    const auto *pa = pixelAt(a, cam, at), *pc = pixelAt(c, cam, at);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(int(pa[k]), int(pc[k]), 12) << "at x = " << at.x() << " channel " << k;
  }
  EXPECT_GT(int(pixelAt(c, cam, Vec3(-0.5, 0, 0))[0]), int(pixelAt(c, cam, Vec3(-0.5, 0, 0))[2]) + 60) << "red half";
  EXPECT_GT(int(pixelAt(c, cam, Vec3(0.5, 0, 0))[2]), int(pixelAt(c, cam, Vec3(0.5, 0, 0))[0]) + 60) << "blue half";
  // The whole picture: the glb draws what the model drew (edges of the cap aside).
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4)
    differ += std::abs(int(a.rgba[i]) - int(c.rgba[i])) + std::abs(int(a.rgba[i + 2]) - int(c.rgba[i + 2])) > 60;
  EXPECT_LT(differ, a.rgba.size() / 4 / 50) << "pixels that differ";
}

TEST(Renderer, SolidTextureColorsTheCutFace) {
  model::Model m = cutSphere(Color{0.3f, 0.8f, 0.3f, 1});
  const geometry::Camera cam = geometry::Camera::framing(Vec3(-1, -1, -1), Vec3(1, 1, 1), 0, 0, 160, 160);  // from +z
  const Vec3 left(-0.5, 0.2, 0), right(0.5, -0.2, 0);
  const io::Image plain = render::renderHeadless(m, cam);
  for (const Vec3& p : {left, right}) {
    const auto* c = pixelAt(plain, cam, p);
    EXPECT_GT(c[1], c[0] + 40) << "untextured, the cap shows the green material";
  }
  m.region("ball").derived.set(redBlueTexture());
  const io::Image img = render::renderHeadless(m, cam);
  const auto* l = pixelAt(img, cam, left);
  const auto* r = pixelAt(img, cam, right);
  EXPECT_GT(l[0], l[1] + 80) << "the painted interior is red where x < 0";
  EXPECT_GT(l[0], l[2] + 80);
  EXPECT_GT(r[2], r[0] + 80) << "and blue where x > 0";
  EXPECT_GT(r[2], r[1] + 80);
  // The outer wall takes the texture too: from behind (-z) the sphere's skin is red and blue.
  const geometry::Camera back = geometry::Camera::framing(Vec3(-1, -1, -1), Vec3(1, 1, 1), 180, 0, 160, 160);
  const io::Image skin = render::renderHeadless(m, back);
  const auto* sl = pixelAt(skin, back, Vec3(-0.5, 0, -0.8));
  const auto* sr = pixelAt(skin, back, Vec3(0.5, 0, -0.8));
  EXPECT_GT(sl[0], sl[2] + 60);
  EXPECT_GT(sr[2], sr[0] + 60);
}

TEST(Renderer, SolidTextureIsSampledAtTheNearestVoxel) {
  // A box's front face (z = 1) over a checker of red, green and blue voxels 0.2 wide; points a
  // third of a voxel off each center show that voxel's color, as SolidTexture::sample gives it.
  auto t = std::make_shared<volume::SolidTexture>();
  t->grid = volume::ColorGrid(volume::Index3(12, 12, 12), 0, volume::GridTransform{Vec3::Constant(-1.05), 0.2});
  const Color rgb[3] = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}};
  for (int k = 0; k < 12; ++k)
    for (int j = 0; j < 12; ++j)
      for (int i = 0; i < 12; ++i) t->grid.set(i, j, k, volume::packColor(rgb[(i + 2 * j + k) % 3]));
  model::Model m;
  model::Region r;
  r.name = "box";
  r.surface = std::make_shared<const geometry::Mesh>(geometry::makeBox(Vec3(2, 2, 2)));
  r.derived.set(std::shared_ptr<const volume::SolidTexture>(t));
  m.add(r);
  const geometry::Camera cam = geometry::Camera::framing(Vec3(-1, -1, -1), Vec3(1, 1, 1), 0, 0, 240, 240);
  render::RenderOptions opt;
  opt.silhouettes = false;
  const io::Image img = render::renderHeadless(m, cam, opt);
  int checked = 0;
  for (int j = 1; j < 10; ++j)
    for (int i = 1; i < 10; ++i)
      for (const Vec2 off : {Vec2(0.3, 0.3), Vec2(-0.3, 0.3), Vec2(0.3, -0.3), Vec2(-0.3, -0.3)}) {
        const Vec3 w(-1.05 + 0.2 * (i + off.x()), -1.05 + 0.2 * (j + off.y()), 1.0);
        const Color want = volume::unpackColor(t->sample(w));
        const auto* c = pixelAt(img, cam, w);
        const int channel = want.r > 0.5f ? 0 : want.g > 0.5f ? 1 : 2;
        EXPECT_GT(c[channel], c[(channel + 1) % 3] + 60) << "at " << w.transpose();
        EXPECT_GT(c[channel], c[(channel + 2) % 3] + 60) << "at " << w.transpose();
        ++checked;
      }
  EXPECT_EQ(checked, 324);
}

TEST(Renderer, GroupTextureWinsOverSolidTexture) {
  geometry::Mesh box = geometry::makeBox(Vec3(1, 1, 1));
  box.groups.assign(box.triangles.size(), 0);
  for (std::size_t t = 0; t < box.triangles.size(); ++t) {
    bool top = true;
    for (auto v : box.triangles[t]) top = top && box.positions[v].y() > 0.49;
    if (top) box.groups[t] = 1;
  }
  auto green = std::make_shared<io::Image>(2, 2);
  for (int i = 0; i < 4; ++i) green->rgba[std::size_t(4 * i + 1)] = 255, green->rgba[std::size_t(4 * i + 3)] = 255;
  model::Model m;
  model::Region r;
  r.name = "box";
  r.surface = std::make_shared<const geometry::Mesh>(box);
  r.groupTextures.push_back(model::GroupTexture{1, green, Vec3(0, 0.5, 0), Vec3::UnitX(), Vec3::UnitZ(), Vec2(-0.5, -0.5), Vec2(0.5, 0.5)});
  r.derived.set(redBlueTexture());
  m.add(r);
  const geometry::Camera top = geometry::Camera::framing(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5), 0, 90, 64, 64);
  const io::Image fromTop = render::renderHeadless(m, top);
  const auto* t = pixelAt(fromTop, top, Vec3(-0.25, 0.5, 0));
  EXPECT_GT(t[1], t[0] + 60) << "the top face keeps its green cap texture";
  const geometry::Camera front = geometry::Camera::framing(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5), 0, 0, 64, 64);
  const io::Image fromFront = render::renderHeadless(m, front);
  const auto* f = pixelAt(fromFront, front, Vec3(-0.25, 0, 0.5));
  EXPECT_GT(f[0], f[1] + 60) << "the untextured front face shows the solid texture's red";
}

TEST(Renderer, ParticlesAreDrawnAsBillboardsOrMeshes) {
  model::Model m = sphereModel(Color{0.6f, 0.6f, 0.6f, 1});
  // In front of the sphere (toward the camera at +z): a dab and a stroke; inside it, a dab.
  const Vec3 dab(0, 0, 1.3), stroke(0, 0.7, 1.2), inside(0.4, -0.4, 0);
  m.region("ball").derived.set(std::make_shared<const model::ParticleSet>(particles({{dab, 0}, {stroke, 1}, {inside, 0}}, Color{1, 0, 1, 1})));
  const geometry::Camera cam = geometry::Camera::framing(Vec3(-1.5, -1.5, -1.5), Vec3(1.5, 1.5, 1.5), 0, 0, 200, 200);
  auto magenta = [](const std::uint8_t* c) { return c[0] > c[1] + 80 && c[2] > c[1] + 80; };
  render::RenderOptions opt;
  const io::Image none = render::renderHeadless(m, cam, opt);
  EXPECT_FALSE(magenta(pixelAt(none, cam, dab))) << "ParticleDisplay::None draws no particles";
  opt.particles = render::ParticleDisplay::Billboards;
  const io::Image bb = render::renderHeadless(m, cam, opt);
  EXPECT_TRUE(magenta(pixelAt(bb, cam, dab)));
  EXPECT_TRUE(magenta(pixelAt(bb, cam, stroke + Vec3(0.3, 0, 0)))) << "a disc at each sample point";
  EXPECT_TRUE(magenta(pixelAt(bb, cam, stroke))) << "and a stretched one between them";
  EXPECT_FALSE(magenta(pixelAt(bb, cam, inside))) << "the sphere's surface hides the particle inside it";
  const auto* edge = pixelAt(bb, cam, dab + Vec3(0.22, 0, 0));  // outside the disc (radius 0.15)
  EXPECT_FALSE(magenta(edge));
  opt.particles = render::ParticleDisplay::Meshes;
  const io::Image meshes = render::renderHeadless(m, cam, opt);
  EXPECT_TRUE(magenta(pixelAt(meshes, cam, dab)));
  EXPECT_TRUE(magenta(pixelAt(meshes, cam, stroke))) << "a tube between the stroke's points";
  EXPECT_FALSE(magenta(pixelAt(meshes, cam, inside)));
}

TEST(Renderer, SoftBillboardsFadeToTheirEdge) {
  model::Model m = sphereModel(Color{0.6f, 0.6f, 0.6f, 1});
  const Vec3 dab(0, 0, 1.3);
  m.region("ball").derived.set(std::make_shared<const model::ParticleSet>(particles({{dab, 0}}, Color{0, 0, 1, 1}, 1.0)));
  const geometry::Camera cam = geometry::Camera::framing(Vec3(-1.5, -1.5, -1.5), Vec3(1.5, 1.5, 1.5), 0, 0, 300, 300);
  render::RenderOptions opt;
  opt.particles = render::ParticleDisplay::Billboards;
  opt.silhouettes = false;
  const io::Image img = render::renderHeadless(m, cam, opt);
  // Radius 0.15, fully soft: alpha 1 - d / radius. The disc is a little larger on screen than
  // at the sphere's depth, so sample well inside.
  const auto* center = pixelAt(img, cam, dab);
  const auto* rim = pixelAt(img, cam, dab + Vec3(0.09, 0, 0));
  EXPECT_GT(center[2] - center[0], 150) << "nearly opaque blue at the center";
  EXPECT_GT(rim[2] - rim[0], 20) << "partly blue toward the edge";
  EXPECT_LT(rim[2] - rim[0], center[2] - center[0] - 60);
}

TEST(Renderer, UnchangedModelUploadsNothing) {
  render::HeadlessContext context;
  render::Renderer renderer;
  model::Model m = sphereModel(Color{0.6f, 0.6f, 0.6f, 1});
  m.region("ball").derived.set(redBlueTexture());
  m.region("ball").derived.set(std::make_shared<const model::ParticleSet>(particles({{Vec3(0, 0, 1.3), 0}}, Color{1, 0, 1, 1})));
  renderer.setModel(m);
  const geometry::Camera cam = geometry::Camera::framing(Vec3(-1.5, -1.5, -1.5), Vec3(1.5, 1.5, 1.5), 0, 0, 64, 64);
  render::RenderOptions opt;
  opt.particles = render::ParticleDisplay::Billboards;
  renderer.renderImage(cam, opt);
  const render::UploadCounts once{1, 1, 1};
  EXPECT_EQ(renderer.uploads(), once);
  const model::Model snapshot = m;  // shares the derived data
  renderer.setModel(snapshot);
  renderer.renderImage(cam, opt);
  EXPECT_EQ(renderer.uploads(), once) << "a re-render of an unchanged model uploads nothing";
  m.region("ball").derived.set(std::make_shared<const model::ParticleSet>(particles({{Vec3(0, 0, 1.2), 0}}, Color{1, 0, 1, 1})));
  renderer.setModel(m);
  EXPECT_EQ(renderer.uploads(), (render::UploadCounts{1, 1, 2})) << "only the new particle set is sent";
}

namespace {
// A solid texture of one color over [-1.1, 1.1]^3 (the painted inside of the unit sphere).
std::shared_ptr<const volume::SolidTexture> plainTexture(const Color& c) {
  auto t = std::make_shared<volume::SolidTexture>();
  t->grid = volume::ColorGrid(volume::Index3(8, 8, 8), volume::packColor(c), volume::GridTransform{Vec3::Constant(-1.1), 2.2 / 7});
  return t;
}

bool magenta(const std::uint8_t* c) { return c[0] > c[1] + 80 && c[2] > c[1] + 80; }
bool cyan(const std::uint8_t* c) { return c[1] > c[0] + 80 && c[2] > c[0] + 80; }
bool orange(const std::uint8_t* c) { return c[0] > c[2] + 80 && c[1] > c[2] + 30; }

int countPixels(const io::Image& img, bool (*is)(const std::uint8_t*)) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) n += is(img.pixel(x, y));
  return n;
}

// Magenta particles at `hidden`, cyan ones at `shown`: dabs, and strokes (0.6 long along x).
std::shared_ptr<const model::ParticleSet> twoColorParticles(const std::vector<std::pair<Vec3, int>>& hidden,
                                                            const std::vector<std::pair<Vec3, int>>& shown) {
  model::ParticleSet s = particles(hidden, Color{1, 0, 1, 1});
  const model::ParticleSet c = particles(shown, Color{0, 1, 1, 1});
  s.particles.insert(s.particles.end(), c.particles.begin(), c.particles.end());
  return std::make_shared<const model::ParticleSet>(std::move(s));
}

// The unit sphere voxelized and split by the plane x = 0 through `splitCamera` (from +z): a
// stroke down the screen's middle, its left (world +x) hidden.
model::Model splitSphere(const geometry::Camera& splitCamera) {
  model::Model m;
  model::applyOperation(m, model::Operation{"add_primitive", {}, std::nullopt, {{"shape", "sphere"}, {"radius", 1.0}, {"name", "ball"}}});
  model::applyOperation(m, model::Operation{"voxelize_region", {}, std::nullopt, {{"region", "ball"}, {"resolution", 48}}});
  const Vec3 c = splitCamera.project(Vec3::Zero());
  model::applyOperation(m, model::Operation{"split", {geometry::Stroke({Vec2(c.x(), 20), Vec2(c.x(), splitCamera.height - 20.0)})}, splitCamera, {}});
  return m;
}

std::vector<render::ParticleDisplay> particleModes() { return {render::ParticleDisplay::Billboards, render::ParticleDisplay::Meshes}; }
}  // namespace

TEST(Renderer, SplitHidesTheParticlesOfTheHiddenSide) {
  geometry::Camera splitCamera;
  splitCamera.eye = Vec3(0, 0, 4);
  model::Model m = splitSphere(splitCamera);
  model::Region& ball = m.region("ball");
  ASSERT_EQ(ball.deactivatedParts.size(), 1u);
  // Hidden (x > 0): dabs and a stroke inside the removed half, a stroke crossing into the shown
  // half (its shown point is inside the solid); shown (x < 0): a dab beside the sphere, seen
  // from +x past its outline, and one inside.
  const Vec3 shownDab(-0.3, 0, 1.3);
  ball.derived.set(twoColorParticles({{Vec3(0.5, 0.3, 0), 0}, {Vec3(0.5, -0.3, 0.2), 0}, {Vec3(0.5, 0, -0.4), 1}, {Vec3(0.1, -0.5, 0), 1}},
                                     {{shownDab, 0}, {Vec3(-0.5, 0, 0), 0}}));
  ball.derived.set(plainTexture(Color{1.0f, 0.6f, 0.1f, 1}));
  // Seen from the removed side, facing the section x = 0.
  const geometry::Camera cam = geometry::Camera::framing(Vec3(-1.5, -1.5, -1.5), Vec3(1.5, 1.5, 1.5), 90, 0, 200, 200);
  ASSERT_NEAR(cam.forward().dot(Vec3(-1, 0, 0)), 1.0, 1e-9);
  for (const auto mode : particleModes()) {
    render::RenderOptions opt;
    opt.particles = mode;
    const io::Image img = render::renderHeadless(m, cam, opt);
    EXPECT_EQ(countPixels(img, magenta), 0) << "no particle of the hidden side is drawn";
    EXPECT_TRUE(cyan(pixelAt(img, cam, shownDab))) << "the shown side's particles are";
    EXPECT_TRUE(orange(pixelAt(img, cam, Vec3(0, 0.3, 0)))) << "the section shows its painted texture";
    // The same surface without its mask: the hidden side's particles float before the section.
    model::Model unmasked = m;
    unmasked.region("ball").deactivatedParts.clear();
    const io::Image all = render::renderHeadless(unmasked, cam, opt);
    EXPECT_GT(countPixels(all, magenta), 100);
    EXPECT_TRUE(magenta(pixelAt(all, cam, Vec3(0.5, 0.3, 0))));
  }
}

TEST(Renderer, PlaneCutRemovesTheParticlesOfTheCutAwayPart) {
  auto painted = [] {
    model::Model m = sphereModel(Color{0.6f, 0.6f, 0.6f, 1});
    model::Region& r = m.region("ball");
    // Cut away by z > 0 (and x > 0 for the second plane): inside and before the cap; kept: a dab
    // beside the sphere, one above it on the x < 0 side, and a stroke inside.
    r.derived.set(twoColorParticles({{Vec3(0.3, 0.3, 0.4), 0}, {Vec3(0.4, -0.2, 0.5), 0}, {Vec3(0.2, -0.5, 0.3), 1}, {Vec3(0.5, 0.1, 1.2), 0}},
                                    {{Vec3(1.25, 0, -0.3), 0}, {Vec3(-0.5, 0, 1.2), 0}, {Vec3(0, 0, -0.5), 1}}));
    r.derived.set(plainTexture(Color{1.0f, 0.6f, 0.1f, 1}));
    return m;
  };
  const geometry::Camera cam = geometry::Camera::framing(Vec3(-1.5, -1.5, -1.5), Vec3(1.5, 1.5, 1.5), 0, 0, 200, 200);  // from +z
  model::Model one = painted(), two = painted();
  model::applyOperation(one, model::Operation{"plane_cut", {}, std::nullopt, {{"planes", {{0, 0, 1, 0}}}}});
  model::applyOperation(two, model::Operation{"plane_cut", {}, std::nullopt, {{"planes", {{0, 0, 1, 0}, {1, 0, 0, 0}}}}});
  for (const auto mode : particleModes()) {
    render::RenderOptions opt;
    opt.particles = mode;
    const io::Image a = render::renderHeadless(one, cam, opt);
    EXPECT_EQ(countPixels(a, magenta), 0) << "no particle of the cut-away half is drawn";
    EXPECT_FALSE(cyan(pixelAt(a, cam, Vec3(-0.5, 0, 1.2)))) << "z > 0 is cut away whatever x";
    EXPECT_TRUE(cyan(pixelAt(a, cam, Vec3(1.25, 0, -0.3)))) << "the kept half's particles are drawn";
    EXPECT_TRUE(orange(pixelAt(a, cam, Vec3(0.3, 0.3, 0)))) << "the cap shows its painted texture";
    // Two planes remove the intersection of their sides: the wedge x > 0, z > 0.
    const io::Image b = render::renderHeadless(two, cam, opt);
    EXPECT_EQ(countPixels(b, magenta), 0);
    EXPECT_TRUE(cyan(pixelAt(b, cam, Vec3(-0.5, 0, 1.2)))) << "x < 0 is kept by the second plane";
    EXPECT_TRUE(cyan(pixelAt(b, cam, Vec3(1.25, 0, -0.3))));
  }
}

TEST(Renderer, ParticleBuffersFollowTheShownPart) {
  geometry::Camera splitCamera;
  splitCamera.eye = Vec3(0, 0, 4);
  model::Model m = splitSphere(splitCamera);
  m.region("ball").derived.set(twoColorParticles({{Vec3(0.5, 0, 1.3), 0}}, {{Vec3(-0.5, 0, 1.3), 0}}));
  render::HeadlessContext context;
  render::Renderer renderer;
  renderer.setModel(m);
  const std::size_t sets = renderer.uploads().particleSets;
  EXPECT_EQ(sets, 1u);
  renderer.setModel(model::Model(m));
  EXPECT_EQ(renderer.uploads().particleSets, sets) << "same set, surface and masks: nothing sent";
  model::Model other = m;
  other.region("ball").deactivatedParts[0].side = -other.region("ball").deactivatedParts[0].side;
  renderer.setModel(other);
  EXPECT_EQ(renderer.uploads().particleSets, sets + 1) << "other masks: filtered again";
  const geometry::Camera cam = geometry::Camera::framing(Vec3(-1.5, -1.5, -1.5), Vec3(1.5, 1.5, 1.5), 0, 0, 200, 200);
  render::RenderOptions opt;
  opt.particles = render::ParticleDisplay::Billboards;
  const io::Image img = renderer.renderImage(cam, opt);
  EXPECT_TRUE(magenta(pixelAt(img, cam, Vec3(0.5, 0, 1.3)))) << "the other side is shown now";
  EXPECT_FALSE(cyan(pixelAt(img, cam, Vec3(-0.5, 0, 1.3))));
  model::Model cut = other;
  model::applyOperation(cut, model::Operation{"plane_cut", {}, std::nullopt, {{"planes", {{0, 0, 1, -0.5}}}}});
  renderer.setModel(cut);
  EXPECT_EQ(renderer.uploads().particleSets, sets + 2) << "another surface: filtered again";
  EXPECT_FALSE(magenta(pixelAt(renderer.renderImage(cam, opt), cam, Vec3(0.5, 0, 1.3)))) << "z > 0.5 is cut away";
}

TEST(Renderer, BillboardStrokesAreContinuousAndEvenlySoft) {
  // One soft three-point stroke in front of the sphere: each segment one stretched disc, each
  // pixel from its nearest segment, so the joint is as soft as the middle of a segment.
  model::ParticleSet set;
  set.shapes.push_back({{Vec3(-0.4, 0, 0), Vec3(0, 0, 0), Vec3(0.4, 0, 0)}, 0.3, 1.0});
  model::Particle p;
  p.position = Vec3(0, 0, 1.3);
  p.color = Color{0, 0, 1, 1};
  set.particles.push_back(p);
  model::Model m = sphereModel(Color{0.6f, 0.6f, 0.6f, 1});
  m.region("ball").derived.set(std::make_shared<const model::ParticleSet>(std::move(set)));
  const geometry::Camera cam = geometry::Camera::framing(Vec3(-1.5, -1.5, -1.5), Vec3(1.5, 1.5, 1.5), 0, 0, 300, 300);
  render::RenderOptions opt;
  opt.particles = render::ParticleDisplay::Billboards;
  opt.silhouettes = false;
  const io::Image img = render::renderHeadless(m, cam, opt);
  auto blueness = [&](const Vec3& at) {
    const auto* c = pixelAt(img, cam, at);
    return int(c[2]) - int(c[0]);
  };
  for (const double x : {-0.3, -0.2, -0.1, 0.1, 0.2, 0.3}) EXPECT_GT(blueness(Vec3(x, 0, 1.3)), 150) << "opaque along the axis at x " << x;
  const int joint = blueness(Vec3(0, 0.07, 1.3)), middle = blueness(Vec3(0.2, 0.07, 1.3));
  EXPECT_GT(middle, 20) << "partly blue half a radius off the axis";
  EXPECT_LT(middle, 200);
  EXPECT_NEAR(joint, middle, 12) << "the joint's rim is blended once";
}

namespace {
// A ball of radius 1 (grey) with a ball of radius 0.45 (red) inside it, and the screen circle
// the inner ball's silhouette makes through `cam` (its center and radius in pixels).
model::Model ballInBall() {
  model::Model m = sphereModel(Color{0.75f, 0.75f, 0.72f, 1});
  model::Region inner;
  inner.name = "core";
  inner.material.color = Color{0.9f, 0.2f, 0.2f, 1};
  inner.surface = std::make_shared<const geometry::Mesh>(geometry::makeUvSphere(0.45, 64, 32));
  m.add(inner);
  return m;
}
struct ScreenCircle {
  Vec2 center;
  double radius;
};
ScreenCircle outlineOf(const geometry::Camera& cam, double r) {
  const Vec3 c = cam.project(Vec3::Zero());
  double radius = 0;
  for (int i = 0; i < 200; ++i)
    for (int j = 1; j < 100; ++j) {
      const double th = 2 * M_PI * i / 200, ph = M_PI * j / 100;
      const Vec3 p = cam.project(r * Vec3(std::sin(ph) * std::cos(th), std::cos(ph), std::sin(ph) * std::sin(th)));
      radius = std::max(radius, std::hypot(p.x() - c.x(), p.y() - c.y()));
    }
  return {Vec2(c.x(), c.y()), radius};
}
// Whether each of `n` angles round `circle` has a dark pixel within 2 px of it (in a pixel
// darker by 40 than the same angle 6 px inside and outside the circle).
std::vector<bool> darkAround(const io::Image& img, const ScreenCircle& circle, int n) {
  std::vector<bool> dark(std::size_t(n), false);
  auto lum = [&](double r, double th) {
    const int x = int(circle.center.x() + r * std::cos(th)), y = int(circle.center.y() + r * std::sin(th));
    return luminance(img.pixel(std::clamp(x, 0, img.width - 1), std::clamp(y, 0, img.height - 1)));
  };
  for (int i = 0; i < n; ++i) {
    const double th = 2 * M_PI * i / n;
    const int around = std::min(lum(circle.radius - 6, th), lum(circle.radius + 6, th));
    for (double d = -2; d <= 2; d += 0.5)
      if (lum(circle.radius + d, th) < around - 40) dark[std::size_t(i)] = true;
  }
  return dark;
}
}  // namespace

TEST(Renderer, HiddenSilhouettesAreBrokenLines) {
  const model::Model m = ballInBall();
  const geometry::Camera cam = geometry::Camera::framing(Vec3(-1, -1, -1), Vec3(1, 1, 1), 0, 0, 320, 320);
  const ScreenCircle inner = outlineOf(cam, 0.45);
  ASSERT_GT(inner.radius, 40);
  render::RenderOptions on;
  on.hiddenLines = true;
  const std::vector<bool> dashed = darkAround(render::renderHeadless(m, cam, on), inner, 360);
  const std::vector<bool> plain = darkAround(render::renderHeadless(m, cam), inner, 360);
  const auto count = [](const std::vector<bool>& v) { return int(std::count(v.begin(), v.end(), true)); };
  EXPECT_LT(count(plain), 10) << "no line where the inner ball hides behind the outer one, with the option off";
  // Broken: dark and light runs alternate all the way round.
  int runs = 0;
  for (std::size_t i = 0; i < dashed.size(); ++i) runs += dashed[i] && !dashed[(i + 1) % dashed.size()];
  EXPECT_GT(count(dashed), 360 / 5) << "the hidden silhouette is drawn";
  EXPECT_LT(count(dashed), 360 * 4 / 5) << "and broken";
  EXPECT_GT(runs, 12) << "in many dashes";
  // The outer ball's own (visible) silhouette stays a solid line.
  const ScreenCircle outer = outlineOf(cam, 1.0);
  const std::vector<bool> rim = darkAround(render::renderHeadless(m, cam, on), ScreenCircle{outer.center, outer.radius - 1}, 360);
  EXPECT_GT(count(rim), 360 * 9 / 10);
}

TEST(Renderer, XrayShowsWhatTheFrontSurfaceHides) {
  const model::Model m = ballInBall();
  const geometry::Camera cam = geometry::Camera::framing(Vec3(-1, -1, -1), Vec3(1, 1, 1), 0, 0, 200, 200);
  render::RenderOptions xray;
  xray.xray = 0.4f;
  const io::Image opaque = render::renderHeadless(m, cam), seeThrough = render::renderHeadless(m, cam, xray);
  const ScreenCircle inner = outlineOf(cam, 0.45), outer = outlineOf(cam, 1.0);
  const auto* o = opaque.pixel(int(inner.center.x()), int(inner.center.y()));
  const auto* x = seeThrough.pixel(int(inner.center.x()), int(inner.center.y()));
  EXPECT_NEAR(o[0], o[1], 25) << "opaque: the grey outer ball covers the core";
  EXPECT_GT(x[0], x[1] + 40) << "X-ray: the red core shows through it";
  // Between the core and the outer rim, X-ray shows the outer ball's back and the background
  // through it: lighter than the core, but still the ball's grey.
  const int px = int(inner.center.x() + 0.5 * (inner.radius + outer.radius)), py = int(inner.center.y());
  EXPECT_NEAR(seeThrough.pixel(px, py)[0], seeThrough.pixel(px, py)[1], 25);
}

TEST(Renderer, OneRendererSwitchesBetweenHiddenLinesXrayAndOpaque) {
  // The peeling passes leave no state behind: one Renderer drawing opaque, hidden lines, X-ray
  // with three layers, then opaque again, draws each picture as a fresh one does.
  const model::Model m = ballInBall();
  const geometry::Camera cam = geometry::Camera::framing(Vec3(-1, -1, -1), Vec3(1, 1, 1), 0, 0, 160, 160);
  render::RenderOptions lines, xray;
  lines.hiddenLines = true;
  xray.xray = 0.4f;
  xray.hiddenLayers = 3;
  render::HeadlessContext context;
  render::Renderer renderer;
  renderer.setModel(m);
  const io::Image opaque = renderer.renderImage(cam, {}), dashed = renderer.renderImage(cam, lines), seeThrough = renderer.renderImage(cam, xray);
  EXPECT_EQ(renderer.renderImage(cam, {}).rgba, opaque.rgba);
  EXPECT_NE(dashed.rgba, opaque.rgba);
  EXPECT_NE(seeThrough.rgba, opaque.rgba);
  EXPECT_EQ(renderer.renderImage(cam, lines).rgba, dashed.rgba);
  // A bigger view after a smaller one (the layers' buffers remade) draws as a fresh renderer.
  const geometry::Camera big = geometry::Camera::framing(Vec3(-1, -1, -1), Vec3(1, 1, 1), 0, 0, 240, 200);
  const io::Image bigDashed = renderer.renderImage(big, lines);
  EXPECT_EQ(bigDashed.rgba, render::renderHeadless(m, big, lines).rgba);
}

TEST(Renderer, ACapShadesFlatWhereAWallMeetsItAtAShallowAngle) {
  // #17 item 12: a dark wedge crossed the organ's cap seen square-on. A wall meeting the cap's
  // rim at 38 degrees (inside the 40-degree crease angle) tilted the normals of the long cap
  // triangles reaching that rim. A cap (group 2) is flat, so it shades in one color.
  geometry::Mesh m;
  m.positions = {Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0), Vec3(3.364, -1, -1.847), Vec3(3.364, 1, -1.847)};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2}};
  m.groups = {2, 2, 1, 1};  // the cap, then a wall sloping away from its right edge
  model::Model model;
  model::Region r;
  r.name = "cut";
  r.material.color = Color{0.8f, 0.4f, 0.3f, 1};
  r.surface = std::make_shared<const geometry::Mesh>(m);
  model.add(r);
  geometry::Camera cam = geometry::Camera::framing(Vec3(-1.2, -1.2, -0.1), Vec3(1.2, 1.2, 0.1), 0, 0, 160, 160);
  render::RenderOptions toon;  // banded: no view-dependent terms, one band for one normal
  toon.toon = true;
  toon.silhouettes = false;
  const io::Image img = render::renderHeadless(model, cam, toon);
  int lo = 255, hi = 0;
  for (double u = -0.8; u <= 0.8; u += 0.1)
    for (double v = -0.8; v <= 0.8; v += 0.1) {
      const Vec3 p = cam.project(Vec3(u, v, 0));
      const int l = luminance(img.pixel(int(p.x()), int(p.y())));
      lo = std::min(lo, l);
      hi = std::max(hi, l);
    }
  EXPECT_LE(hi - lo, 2) << "the cap is one color across";
}

// A dragged cut's view: the whole surfaces clipped by the plane and the caps alone
// (ModelCutter::cutCaps, addCaps) look like the full cut.
TEST(Renderer, ClippedSurfacesWithTheCapsAloneLookLikeTheFullCut) {
  model::Model fruit;
  model::applyOperation(fruit, model::Operation{"add_primitive", {}, std::nullopt, {{"shape", "sphere"}, {"name", "rind"}, {"radius", 1.0}, {"color", {0.3, 0.6, 0.2}}}});
  model::applyOperation(fruit, model::Operation{"add_primitive", {}, std::nullopt, {{"shape", "sphere"}, {"name", "flesh"}, {"radius", 0.8}, {"color", {0.95, 0.6, 0.3}}}});
  model::applyOperation(fruit, model::Operation{"add_primitive", {}, std::nullopt, {{"shape", "sphere"}, {"name", "seed"}, {"radius", 0.3}, {"hollow_when_cut", true}}});
  const std::vector<cut::Plane> planes{{Vec3(0.2, 0.1, 1.0), -0.1}};
  const cut::ModelCutter cutter(fruit);
  model::Model full = fruit;
  cutter.cut(planes, full);
  cut::ModelCaps caps;
  cutter.cutCaps(planes, caps);
  model::Model clipped = fruit;
  cut::addCaps(caps, clipped);
  ASSERT_EQ(clipped.size(), fruit.size() + 2);  // the rind's and the flesh's caps

  const geometry::Camera cam = geometry::Camera::framing(Vec3(-1, -1, -1), Vec3(1, 1, 1), 25, 20, 160, 160);
  render::RenderOptions options;
  options.silhouettes = false;  // the cap rims are creases in one, smooth in the other
  const io::Image a = render::renderHeadless(full, cam, options);
  options.clipPlanes = planes;
  const io::Image b = render::renderHeadless(clipped, cam, options);
  render::RenderOptions unclippedOptions = options;
  unclippedOptions.clipPlanes.clear();
  const io::Image c = render::renderHeadless(clipped, cam, unclippedOptions);
  int differ = 0, differUnclipped = 0, model = 0;
  for (int y = 0; y < 160; ++y)
    for (int x = 0; x < 160; ++x) {
      const int la = luminance(a.pixel(x, y)), lb = luminance(b.pixel(x, y)), lc = luminance(c.pixel(x, y));
      const auto* pa = a.pixel(x, y);
      model += std::abs(int(pa[0]) - int(pa[2])) > 30 || la < 150;  // not the grey-blue background
      differ += std::abs(la - lb) > 40;
      differUnclipped += std::abs(la - lc) > 40;
    }
  RecordProperty("model_pixels", model);
  RecordProperty("differing_clipped", differ);
  RecordProperty("differing_unclipped", differUnclipped);
  if (const char* dir = std::getenv("CUTAWAY_TEST_IMAGES")) {
    io::savePng(std::filesystem::path(dir) / "clip-full.png", a);
    io::savePng(std::filesystem::path(dir) / "clip-caps.png", b);
  }
  ASSERT_GT(model, 4000);
  EXPECT_LT(differ, model / 25) << "clipped + caps shows what the cut shows";
  EXPECT_GT(differUnclipped, model / 10) << "without the clip the rind hides the caps";
}
