// A dragged plane must not touch the heap: after warm-up, a whole cut (geometry, cap
// triangulation, cap texture) allocates nothing. Counted by replacing operator new, so this is
// its own executable, built without the sanitizers (they own operator new).

#include <gtest/gtest.h>

#include <span>

#include "cutaway/cut/cap_texture.h"
#include "cutaway/cut/plane_cut.h"
#include "cutaway/geometry/triangulate.h"
#include "fixtures/allocation_counter.h"
#include "fixtures/organ_model.h"

using namespace cutaway;

TEST(CutAllocation, DraggedPlaneAllocatesNothingAfterWarmUp) {
  const geometry::Mesh outer = fixtures::lumpyBlob(1, 48);
  const std::vector<geometry::Mesh> vessels = fixtures::vesselField(3, 60, 24, outer);
  const cut::PlaneCutter cutter(outer, vessels);
  cut::OrthoImages images;
  for (io::Image* img : {&images.z, &images.y, &images.x}) {
    *img = io::Image(64, 64);
    for (std::size_t k = 0; k < img->rgba.size(); ++k) img->rgba[k] = std::uint8_t(k * 37);
  }
  images.bounds = outer.bounds();
  cut::CapMaterial material;
  material.images = &images;
  cut::CapTextureOptions texOptions;
  texOptions.columns = texOptions.rows = 128;
  cut::CapTexturer texturer;
  cut::CutResult result;
  for (const bool fill : {false, true}) {
    cut::CutOptions options;
    options.fillInner = fill;
    // A drag: the plane sweeps back and forth, tilting, and the loops and holes change.
    auto step = [&](int i) {
      const double t = 0.08 * std::sin(0.3 * i);
      const cut::Plane planes[2] = {cut::Plane{Vec3(0.1 * std::cos(0.2 * i), 0.2, 1.0), t}, cut::Plane{Vec3(1, 0.1, 0), 0.5}};
      cutter.cut(std::span(planes, 1 + i % 2), options, result);
      return texturer.texture(result.solid, cut::kGroupCap, result.frames[0], material, texOptions).coveredTexels;
    };
    std::size_t covered = 0;
    for (int i = 0; i < 60; ++i) covered += step(i);  // warm-up: one full sweep
    const std::size_t before = fixtures::allocationCount();
    for (int i = 0; i < 60; ++i) covered += step(i);
    EXPECT_EQ(fixtures::allocationCount() - before, 0u) << (fill ? "with" : "without") << " filled inner solids";
    EXPECT_GT(covered, 0u);
    EXPECT_FALSE(result.solid.empty());
    EXPECT_GT(result.stats.holes, 0u);
  }
}

TEST(CutAllocation, TriangulatorReusesItsBuffers) {
  geometry::LoopTriangulator tri;
  std::vector<Vec2> points;
  const std::uint32_t sizes[2] = {200, 50};
  for (int i = 0; i < 200; ++i) points.emplace_back(3 * std::cos(i * 2 * M_PI / 200), 2 * std::sin(i * 2 * M_PI / 200));
  for (int i = 0; i < 50; ++i) points.emplace_back(0.5 * std::cos(-i * 2 * M_PI / 50), 0.5 * std::sin(-i * 2 * M_PI / 50));
  std::vector<Tri> out;
  tri.triangulate(points, sizes, out);
  const std::size_t before = fixtures::allocationCount();
  for (int k = 0; k < 10; ++k) tri.triangulate(points, sizes, out);
  EXPECT_EQ(fixtures::allocationCount() - before, 0u);
  EXPECT_EQ(out.size(), 250u);  // n + 2h - 2 with one hole
}
