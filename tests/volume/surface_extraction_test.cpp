#include "cutaway/volume/surface_extraction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

#include "cutaway/geometry/mesh_topology.h"
#include "fixtures/mesh_fixtures.h"

using namespace cutaway;
using namespace cutaway::volume;

namespace {

template <class F>
ScalarGrid sampled(int n, double size, F&& f) {
  GridTransform t{Vec3::Constant(-0.5 * size), size / (n - 1)};
  ScalarGrid g(Index3(n, n, n), float(3 * t.voxelSize), t);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        // Clamped to a narrow band, as sketch volumes store them, so far bricks are uniform.
        const double band = 3 * t.voxelSize;
        g.set(i, j, k, float(std::clamp(double(f(t.toWorld(Vec3(i, j, k)))), -band, band)));
      }
  g.compact();
  return g;
}

void expectClosed(const geometry::Mesh& m, long genus, const std::string& what) {
  auto t = geometry::analyzeTopology(m);
  EXPECT_TRUE(t.watertight()) << what << " boundary " << t.boundaryEdges << " nonmanifold " << t.nonManifoldEdges;
  EXPECT_TRUE(t.manifold()) << what << " nonmanifold vertices " << t.nonManifoldVertices;
  EXPECT_TRUE(t.oriented()) << what;
  EXPECT_EQ(t.genus(), genus) << what;
  EXPECT_GT(geometry::signedVolume(m), 0) << what;
}

// Two cells side by side along `axis` (a 3 x 2 x 2 grid turned), corner q inside where bit q
// of `pattern` is set (q: two bits across the pair, then 0..2 along it), each value's size
// from magnitude().
template <class F>
ScalarGrid cellPair(int axis, int pattern, F&& magnitude) {
  Index3 dims(2, 2, 2);
  dims[axis] = 3;
  ScalarGrid g(dims, 1.0f);
  for (int q = 0; q < 12; ++q) {
    Index3 at;
    at[(axis + 1) % 3] = q & 1;
    at[(axis + 2) % 3] = (q >> 1) & 1;
    at[axis] = q >> 2;
    const float m = magnitude();
    g.set(at.x(), at.y(), at.z(), ((pattern >> q) & 1) ? -m : m);
  }
  return g;
}

}  // namespace

TEST(SurfaceExtraction, EveryCaseGivesAClosedManifold) {
  // Each of the 256 corner patterns alone in a 2x2x2 grid, closed by the background.
  for (int c = 1; c < 255; ++c) {
    ScalarGrid g(Index3(2, 2, 2), 1.0f);
    for (int q = 0; q < 8; ++q) g.set(q & 1, (q >> 1) & 1, (q >> 2) & 1, ((c >> q) & 1) ? -1.0f : 1.0f);
    geometry::Mesh m = extractSurface(g);
    auto t = geometry::analyzeTopology(m);
    ASSERT_TRUE(t.watertight() && t.oriented()) << "case " << c;
  }
}

TEST(SurfaceExtraction, EveryPairOfCellsSharingAFaceMeetsInAManifold) {
  // Two cells side by side, each of the 2^12 corner patterns: where both cells run a tunnel
  // through their shared ambiguous face, their triangulations must not both cross that face on
  // the same diagonal (that edge would be in four triangles).
  for (int axis = 0; axis < 3; ++axis)
    for (int c = 1; c < 4095; ++c) {
      const ScalarGrid g = cellPair(axis, c, [] { return 1.0f; });
      const geometry::MeshTopology t = geometry::analyzeTopology(extractSurface(g));
      ASSERT_EQ(t.nonManifoldEdges, 0u) << "axis " << axis << " pattern " << c;
      ASSERT_TRUE(t.watertight() && t.oriented()) << "axis " << axis << " pattern " << c;
    }
}

TEST(SurfaceExtraction, AmbiguousFacesDecidedByTheirValuesStayManifoldBetweenCells) {
  // The pairs again with random magnitudes, so the asymptotic decider joins some ambiguous
  // faces' inside corners and separates others (values of one sign only: no ties).
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> magnitude(0.05f, 1.0f);
  for (int trial = 0; trial < 2; ++trial)
    for (int axis = 0; axis < 3; ++axis)
      for (int c = 1; c < 4095; ++c) {
        const ScalarGrid g = cellPair(axis, c, [&] { return magnitude(rng); });
        const geometry::MeshTopology t = geometry::analyzeTopology(extractSurface(g));
        ASSERT_TRUE(t.watertight() && t.oriented() && t.manifold()) << "axis " << axis << " pattern " << c << " non-manifold edges " << t.nonManifoldEdges;
      }
}

TEST(SurfaceExtraction, ANegatedFieldGivesTheSameTrianglesReversed) {
  // Complementary fields (the two parts of a division, away from the outer surface) must draw
  // one interface: every triangle of one is a triangle of the other, turned the other way.
  // Random values make ambiguous faces everywhere; values of +-1 only make every one a tie.
  for (const bool ties : {false, true}) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> magnitude(0.05f, 1.0f);
    std::bernoulli_distribution negative(0.5);
    ScalarGrid g(Index3(14, 14, 14), 1.0f), negated(Index3(14, 14, 14), -1.0f);
    for (int k = 0; k < 14; ++k)
      for (int j = 0; j < 14; ++j)
        for (int i = 0; i < 14; ++i) {
          const float m = ties ? 1.0f : magnitude(rng);
          const float v = negative(rng) ? -m : m;
          g.set(i, j, k, v);
          negated.set(i, j, k, -v);
        }
    ExtractOptions open;
    open.closeAtBorder = false;
    const geometry::Mesh a = extractSurface(g, open), b = extractSurface(negated, open);
    ASSERT_EQ(a.triangles.size(), b.triangles.size()) << (ties ? "ties" : "no ties");
    EXPECT_EQ(fixtures::trianglesFoundReversed(a, b), a.triangles.size()) << (ties ? "ties" : "no ties");
  }
}

TEST(SurfaceExtraction, SphereIsAccurateClosedGenus0) {
  const double r = 0.8;
  ScalarGrid g = sampled(64, 2.0, [&](const Vec3& p) { return p.norm() - r; });
  geometry::Mesh m = extractSurface(g);
  expectClosed(m, 0, "sphere");
  const double exact = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(geometry::signedVolume(m), exact, 0.01 * exact);
  for (const auto& p : m.positions) EXPECT_NEAR(p.norm(), r, g.transform().voxelSize * 0.1);
  EXPECT_LT(g.allocatedBricks(), g.brickCount());  // the interior and exterior are uniform bricks
}

TEST(SurfaceExtraction, TorusAndRandomBlobsAreClosedManifolds) {
  ScalarGrid torus = sampled(72, 2.4, [](const Vec3& p) {
    const double q = std::hypot(p.x(), p.z()) - 0.7;
    return std::hypot(q, p.y()) - 0.3;
  });
  expectClosed(extractSurface(torus), 1, "torus");
  // Sums of random bumps produce saddles and ambiguous faces everywhere.
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<Vec3> centers;
    for (int i = 0; i < 12; ++i) centers.emplace_back(0.6 * u(rng), 0.6 * u(rng), 0.6 * u(rng));
    ScalarGrid g = sampled(40, 2.0, [&](const Vec3& p) {
      double f = 0;
      for (const auto& c : centers) f += std::exp(-30 * (p - c).squaredNorm());
      return 0.3 - f;
    });
    geometry::Mesh m = extractSurface(g);
    auto t = geometry::analyzeTopology(m);
    EXPECT_TRUE(t.watertight() && t.manifold() && t.oriented()) << trial;
  }
}

TEST(SurfaceExtraction, ShapeTouchingTheBorderIsClosedByTheBackground) {
  ScalarGrid g(Index3(10, 10, 10), -1.0f);  // inside everywhere, even outside the grid
  EXPECT_TRUE(extractSurface(g).empty());
  ScalarGrid box(Index3(10, 10, 10), 1.0f);
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) box.set(i, j, k, -1.0f);  // fills the whole grid
  expectClosed(extractSurface(box), 0, "full grid");
}

TEST(SurfaceExtraction, TaubinSmoothingKeepsVolumeAndTopology) {
  ScalarGrid g = sampled(48, 2.0, [](const Vec3& p) { return std::max({std::abs(p.x()), std::abs(p.y()), std::abs(p.z())}) - 0.6; });
  geometry::Mesh m = extractSurface(g);
  const double before = geometry::signedVolume(m);
  const auto topo = geometry::analyzeTopology(m);
  taubinSmooth(m, 10);
  EXPECT_EQ(geometry::analyzeTopology(m).eulerCharacteristic, topo.eulerCharacteristic);
  EXPECT_NEAR(geometry::signedVolume(m), before, 0.03 * before);  // Taubin does not shrink much
  geometry::Mesh laplace = extractSurface(g);
  taubinSmooth(laplace, 10, 0.5, -0.0);  // plain Laplacian shrinks
  EXPECT_LT(geometry::signedVolume(laplace), geometry::signedVolume(m));
}

TEST(SurfaceExtraction, TaubinSmoothingOfAMeshIsTheSameAfterSmoothingALargerOne) {
  // The smoothing keeps its working memory from call to call: a smaller mesh after a larger one
  // must not read the larger one's neighbour lists. The same mesh smoothed on a fresh thread
  // (fresh memory) is the reference, to the bit.
  ScalarGrid big = sampled(64, 2.0, [](const Vec3& p) { return p.norm() - 0.8; });
  ScalarGrid small = sampled(40, 2.0, [](const Vec3& p) { return std::max(std::abs(p.x()), p.norm() - 0.3) - 0.5; });
  geometry::Mesh reference = extractSurface(small);
  std::thread([&] { taubinSmooth(reference, 10); }).join();
  geometry::Mesh large = extractSurface(big), m = extractSurface(small);
  taubinSmooth(large, 10);
  taubinSmooth(m, 10);
  ASSERT_EQ(m.positions.size(), reference.positions.size());
  for (std::size_t v = 0; v < m.positions.size(); ++v) ASSERT_EQ(m.positions[v], reference.positions[v]) << "vertex " << v;
}

TEST(SurfaceExtraction, CacheReextractsOnlyTouchedBlocksAndGivesTheSameSurface) {
  ScalarGrid g = sampled(96, 2.0, [](const Vec3& p) { return p.norm() - 0.7; });
  SurfaceCache cache;
  geometry::Mesh first = extractSurface(g, {}, &cache);
  const std::size_t all = cache.blocksExtracted();
  EXPECT_GT(all, 0u);
  // Edit one corner of the sphere (a copy shares every other brick).
  ScalarGrid edited = g;
  for (int k = 70; k < 80; ++k)
    for (int j = 40; j < 56; ++j)
      for (int i = 40; i < 56; ++i) edited.set(i, j, k, 0.05f);
  geometry::Mesh incremental = extractSurface(edited, {}, &cache);
  EXPECT_LT(cache.blocksExtracted(), all / 4);
  geometry::Mesh full = extractSurface(edited);
  EXPECT_EQ(incremental.triangleCount(), full.triangleCount());
  EXPECT_NEAR(geometry::signedVolume(incremental), geometry::signedVolume(full), 1e-12);
  EXPECT_TRUE(geometry::analyzeTopology(incremental).watertight());
  // An unchanged grid extracts nothing new.
  extractSurface(edited, {}, &cache);
  EXPECT_EQ(cache.blocksExtracted(), 0u);
}
