#include "cutaway/cut/cap_texture.h"

#include <gtest/gtest.h>

#include <random>

#include "cutaway/error.h"
#include "cutaway/geometry/primitives.h"

using namespace cutaway;
using namespace cutaway::cut;

namespace {

io::Image solid(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  io::Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      auto* p = img.pixel(x, y);
      p[0] = r, p[1] = g, p[2] = b, p[3] = 255;
    }
  return img;
}

OrthoImages rgbImages(ImageBlend blend) {
  OrthoImages im;
  im.z = solid(8, 8, 255, 0, 0);
  im.y = solid(8, 8, 0, 255, 0);
  im.x = solid(8, 8, 0, 0, 255);
  im.bounds.extend(Vec3(-2, -1, -1));
  im.bounds.extend(Vec3(2, 1, 1));
  im.blend = blend;
  return im;
}

}  // namespace

TEST(CapTexture, PointOnTheZPlaneTakesTheFirstImage) {
  OrthoImages im = rgbImages(ImageBlend::InverseDistance);
  for (const Vec3& p : {Vec3(0.7, 0.3, 0.0), Vec3(-1.9, -0.8, 0.0), Vec3(1.0, 0.5, 0.0)}) {
    Color c = sampleOrtho(im, p);
    EXPECT_NEAR(c.r, 1.0, 1e-6);
    EXPECT_NEAR(c.g, 0.0, 1e-6);
    EXPECT_NEAR(c.b, 0.0, 1e-6);
  }
  EXPECT_NEAR(sampleOrtho(im, Vec3(0.0, 0.4, 0.7)).b, 1.0, 1e-6);  // on the x plane: third image
}

TEST(CapTexture, WeightsSumToOneInBothBlends) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (auto blend : {ImageBlend::InverseDistance, ImageBlend::Paper}) {
    OrthoImages im = rgbImages(blend);
    for (int i = 0; i < 1000; ++i) {
      auto w = orthoWeights(im, Vec3(2 * u(rng), u(rng), u(rng)));
      EXPECT_NEAR(w[0] + w[1] + w[2], 1.0, 1e-12);
      for (double x : w) EXPECT_GE(x, 0.0);
    }
  }
  // The paper's tents all peak at the center: equal weights there.
  auto w = orthoWeights(rgbImages(ImageBlend::Paper), Vec3(0, 0, 0));
  EXPECT_NEAR(w[0], 1.0 / 3, 1e-12);
  EXPECT_NEAR(w[2], 1.0 / 3, 1e-12);
}

TEST(CapTexture, PixelLookupFollowsThePaper) {
  OrthoImages im = rgbImages(ImageBlend::InverseDistance);
  // A two-column first image: columns run along -x (max_x at column 0).
  im.z = io::Image(2, 1);
  im.z.pixel(0, 0)[0] = 200, im.z.pixel(0, 0)[3] = 255;
  im.z.pixel(1, 0)[0] = 50, im.z.pixel(1, 0)[3] = 255;
  EXPECT_NEAR(sampleOrtho(im, Vec3(1.5, 0.2, 0)).r, 200 / 255.0, 1e-6);
  EXPECT_NEAR(sampleOrtho(im, Vec3(-1.5, 0.2, 0)).r, 50 / 255.0, 1e-6);
}

TEST(CapTexture, CoversExactlyTheCapTexels) {
  // A unit disc cap made by cutting a sphere at its equator.
  geometry::Mesh sphere = geometry::makeUvSphere(1.0, 128, 64);
  CutResult r = cutMeshes(sphere, {}, {Plane{Vec3(0, 1, 0), 0.0}});
  CapMaterial mat;
  mat.color = Color{0.2f, 0.6f, 0.4f, 1};
  CapTextureOptions opt;
  opt.columns = opt.rows = 200;
  opt.dilate = 0;
  CapTexture tex = textureCap(r.solid, kGroupCap, r.frames[0], mat, opt);
  const double texelArea = (tex.hi - tex.lo).prod() / (200.0 * 200.0);
  EXPECT_NEAR(double(tex.coveredTexels) * texelArea, M_PI, 0.01 * M_PI);
  const auto* center = tex.image.pixel(100, 100);
  EXPECT_EQ(center[1], std::uint8_t(std::lround(0.6 * 255)));
  EXPECT_EQ(center[3], 255);
  EXPECT_EQ(tex.image.pixel(0, 0)[3], 0);  // the corner of the box is outside the disc
  EXPECT_THROW(textureCap(r.solid, kGroupCap, r.frames[0], mat, CapTextureOptions{0, 10, 0}), Error);
}

TEST(CapTexture, SamplesAColorGrid) {
  geometry::Mesh sphere = geometry::makeUvSphere(1.0, 64, 32);
  CutResult r = cutMeshes(sphere, {}, {Plane{Vec3(0, 0, 1), 0.0}});
  ColorGrid grid(volume::Index3(21, 21, 21), 0u, volume::GridTransform{Vec3(-1, -1, -1), 0.1});
  for (int k = 0; k < 21; ++k)
    for (int j = 0; j < 21; ++j)
      for (int i = 0; i < 21; ++i) grid.set(i, j, k, i < 10 ? 0xff0000ffu : 0xffff0000u);  // red for x < 0, blue for x > 0
  CapMaterial mat;
  mat.grid = &grid;
  CapTexture tex = textureCap(r.solid, kGroupCap, r.frames[0], mat, CapTextureOptions{64, 64, 0});
  // Find a covered texel on each side of x = 0 through the frame.
  const Vec3 left = r.frames[0].to3d(Vec2(-0.5, 0)), right = r.frames[0].to3d(Vec2(0.5, 0));
  auto texelAt = [&](const Vec3& p) {
    Vec2 q = r.frames[0].to2d(p);
    int i = int((q.x() - tex.lo.x()) / (tex.hi - tex.lo).x() * 64), j = int((q.y() - tex.lo.y()) / (tex.hi - tex.lo).y() * 64);
    return tex.image.pixel(i, 63 - j);
  };
  const auto* a = texelAt(left.x() < 0 ? left : right);
  const auto* b = texelAt(left.x() < 0 ? right : left);
  EXPECT_EQ(a[0], 255);
  EXPECT_EQ(a[2], 0);
  EXPECT_EQ(b[2], 255);
  EXPECT_EQ(b[0], 0);
}

TEST(CapTexture, DilatesTheOutlineForFiltering) {
  geometry::Mesh sphere = geometry::makeUvSphere(1.0, 128, 64);
  CutResult r = cutMeshes(sphere, {}, {Plane{Vec3(0, 1, 0), 0.0}});
  CapMaterial mat;
  mat.color = Color{0.2f, 0.6f, 0.4f, 1};
  CapTexture sharp = textureCap(r.solid, kGroupCap, r.frames[0], mat, CapTextureOptions{100, 100, 0});
  CapTexture soft = textureCap(r.solid, kGroupCap, r.frames[0], mat, CapTextureOptions{100, 100, 2});
  int grown = 0, wrong = 0;
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 100; ++x) {
      const auto *a = sharp.image.pixel(x, y), *b = soft.image.pixel(x, y);
      if (a[3] == 255) wrong += b[3] != 255;  // covered texels are unchanged
      if (a[3] == 0 && b[3] == 1) {
        ++grown;
        wrong += b[1] != std::uint8_t(std::lround(0.6 * 255));  // with the neighbour's color
      }
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(grown, 300);      // a rim around the disc's outline of about 2 * pi * 50 texels
  EXPECT_LT(grown, 2 * 800);  // but not the whole background
  EXPECT_EQ(soft.image.pixel(0, 0)[3], 0);
}
