// Analysis and synthesis of owada2008 section 7 on analytic solids: the particles' spacing,
// layering, orientation, choice of guiding boundary, coverage, and the fast synthesizer
// against the literal algorithm.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "cutaway/error.h"
#include "paint/paint_test_util.h"

using namespace cutaway;
using namespace cutaway::paint;
using fixtures::BallDomain;

namespace {

SynthesisInput inputOf(const BallDomain& d, const GuideAnalysis& a, const std::vector<model::ParticleExample>& ex) {
  return SynthesisInput{&d.lattice, &d.inside, &a, &ex};
}

// V_s recomputed from the final particles alone (every particle stamped with its example's
// density): what the synthesis must have left with no selectable voxel.
std::size_t selectableLeft(const BallDomain& d, const GuideAnalysis& a, const model::ParticleSet& s) {
  const double h = d.lattice.transform.voxelSize;
  std::vector<float> vs(d.lattice.count(), 0.f);
  for (std::size_t v = 0; v < vs.size(); ++v)
    if (!d.inside[v]) vs[v] = -INFINITY;
  for (const auto& p : s.particles) {
    const double r = a.examples[p.example].density / h;
    const Vec3 c = d.lattice.transform.toVoxel(p.position);
    for (std::size_t v = 0; v < vs.size(); ++v) {
      const double dist = (d.lattice.coord(v).cast<double>() - c).norm();
      if (dist < r) vs[v] = -INFINITY;
      else if (dist < r + 1) vs[v] += 1;
    }
  }
  std::size_t left = 0;
  for (std::size_t v = 0; v < vs.size(); ++v) {
    if (!(vs[v] > 0)) continue;
    for (const auto& e : a.examples)
      if (std::abs(a.field.values[v] - e.field) <= e.tolerance) {
        ++left;
        break;
      }
  }
  return left;
}

}  // namespace

TEST(SynthesisLattice, CoversTheBoxWithAMargin) {
  geometry::Box3 box;
  box.extend(Vec3(0, 0, 0));
  box.extend(Vec3(2, 1, 0.5));
  const SynthesisLattice l = SynthesisLattice::over(box, 64, 2);
  EXPECT_DOUBLE_EQ(l.transform.voxelSize, 2.0 / 64);
  EXPECT_EQ(l.dims, volume::Index3(68, 36, 20));
  // The first voxel center half a voxel inside the box, less two voxels.
  EXPECT_NEAR(l.center(0).x(), -1.5 * l.transform.voxelSize, 1e-12);
  EXPECT_THROW(SynthesisLattice::over(box, 4), Error);
  EXPECT_THROW(SynthesisLattice::over(geometry::Box3{}, 64), Error);
}

TEST(GuideField, ChoosesTheCombinationThatVariesLeastAndFewerOnTies) {
  double var = -1;
  // Boundary 1 is constant over the examples: it wins alone.
  EXPECT_EQ(chooseCombination({{0.1, 0.5, 0.9}, {0.4, 0.4, 0.4}}, var), std::vector<std::size_t>({1}));
  EXPECT_NEAR(var, 0.0, 1e-15);
  // Equal values everywhere: the fewest boundaries, the lowest index.
  EXPECT_EQ(chooseCombination({{0.3, 0.3}, {0.3, 0.3}, {0.3, 0.3}}, var), std::vector<std::size_t>({0}));
  // Only the minimum of both is constant: {0.2, 0.2} from (0.2, 0.7) and (0.9, 0.2).
  EXPECT_EQ(chooseCombination({{0.2, 0.7}, {0.9, 0.2}}, var), std::vector<std::size_t>({0, 1}));
  EXPECT_NEAR(var, 0.0, 1e-15);
  EXPECT_THROW(chooseCombination({}, var), Error);
}

TEST(GuideField, ExamplePropertiesFollowThePaper) {
  const BallDomain d(64);
  std::vector<model::ParticleExample> ex = fixtures::dabArc(0.6, 0.1, 4);
  ex.push_back(fixtures::fiber(Vec3(0, -0.5, 0), Vec3(0, -0.7, 0)));  // drawn outward, toward the skin
  const GuideAnalysis a = analyzeExamples(d.lattice, d.inside, d.boundaries, ex);
  ASSERT_EQ(a.examples.size(), 5u);
  // d_i: distance to the nearest other example's center (the arc's neighbours, 0.1 apart).
  EXPECT_NEAR(a.examples[1].density, 2 * 0.6 * std::sin(0.1 / 0.6 / 2), 1e-9);
  // f_i: normalized depth under the skin, 1 - r at radius r (within a voxel).
  EXPECT_NEAR(a.examples[0].field, 0.4, 0.04);
  // o_i: the outward fiber runs against grad D_f (which points inward): 180 degrees.
  EXPECT_NEAR(a.examples[4].angle * 180 / M_PI, 180.0, 3.0);
  EXPECT_EQ(a.examples[0].axis, Vec3::Zero());  // a dab has no axis
  EXPECT_THROW(analyzeExamples(d.lattice, d.inside, d.boundaries, {fixtures::dab(Vec3(2, 0, 0))}), Error);
  EXPECT_THROW(analyzeExamples(d.lattice, d.inside, d.boundaries, {}), Error);
}

TEST(GuideField, ExamplesNearTheCoreChooseTheCoresDistance) {
  // Figure 7: a skin at radius 1 and a core of radius 0.25 off the center, at (0.4, 0, 0).
  const Vec3 core(0.4, 0, 0);
  const BallDomain d(64, 1.0, 0.25, core);
  // Dabs 0.1 above the core in several directions: constant distance to the core only.
  std::vector<model::ParticleExample> ex;
  for (const Vec3& dir : {Vec3(0, 1, 0), Vec3(-1, 0.2, 0), Vec3(0.3, -1, 0.2), Vec3(0, 0.3, 1)})
    ex.push_back(fixtures::dab(core + 0.35 * dir.normalized()));
  const GuideAnalysis a = analyzeExamples(d.lattice, d.inside, d.boundaries, ex);
  ASSERT_EQ(a.boundaryNames, std::vector<std::string>({"outside", "core"}));
  EXPECT_EQ(a.chosen, std::vector<std::size_t>({1}));
  // Dabs 0.1 under the skin, away from the core, choose the skin.
  std::vector<model::ParticleExample> skin;
  for (const Vec3& dir : {Vec3(-1, 0, 0), Vec3(-0.5, 1, 0), Vec3(-0.6, -1, 0.2), Vec3(-0.3, 0.3, 1)}) skin.push_back(fixtures::dab(0.9 * dir.normalized()));
  EXPECT_EQ(analyzeExamples(d.lattice, d.inside, d.boundaries, skin).chosen, std::vector<std::size_t>({0}));
}

TEST(GuideField, DilateBoxMarksEveryVoxelWithinReachPerAxis) {
  const volume::Index3 dims(9, 7, 5);
  std::vector<std::uint8_t> mask(std::size_t(dims.prod()), 0);
  std::mt19937 rng(3);
  for (auto& b : mask) b = (rng() % 23) == 0;
  for (int reach : {0, 1, 2}) {
    const std::vector<std::uint8_t> out = dilateBox(mask, dims, reach);
    for (int k = 0; k < dims.z(); ++k)
      for (int j = 0; j < dims.y(); ++j)
        for (int i = 0; i < dims.x(); ++i) {
          bool any = false;  // brute force: a marked voxel within the L-infinity ball
          for (int c = std::max(0, k - reach); c <= std::min(dims.z() - 1, k + reach); ++c)
            for (int b = std::max(0, j - reach); b <= std::min(dims.y() - 1, j + reach); ++b)
              for (int a = std::max(0, i - reach); a <= std::min(dims.x() - 1, i + reach); ++a)
                any = any || mask[std::size_t(a + dims.x() * (b + dims.y() * c))];
          ASSERT_EQ(bool(out[std::size_t(i + dims.x() * (j + dims.y() * k))]), any) << i << " " << j << " " << k << " reach " << reach;
        }
  }
}

// A small region's boundary distances from a box around it: where the crop reports them
// exact they are the whole lattice's bit for bit; a boundary beyond the box is reported
// inexact (or, seen farther than the touch margin, not touching).
TEST(GuideField, CroppedDistancesAreTheWholeLatticesWhereReportedExact) {
  geometry::Box3 cube;
  cube.extend(Vec3::Constant(-1));
  cube.extend(Vec3::Constant(1));
  const SynthesisLattice l = SynthesisLattice::over(cube, 64);
  const Vec3 stone(0.3, 0, 0);
  std::vector<std::uint8_t> inside(l.count()), flesh(l.count()), outside(l.count()), slab(l.count());
  for (std::size_t v = 0; v < l.count(); ++v) {
    const Vec3 c = l.center(v);
    inside[v] = (c - stone).norm() < 0.2;
    outside[v] = c.norm() >= 0.95;
    flesh[v] = !inside[v] && !outside[v];
    slab[v] = !inside[v] && c.x() > 0.42;  // touches the stone on one side only
  }
  const VoxelBox box = VoxelBox::around(l, inside, 12);
  ASSERT_FALSE(box.empty());
  ASSERT_LT(box.size().prod(), volume::Index3(l.dims).prod() / 4);
  std::vector<std::uint8_t> zone;
  {
    std::vector<std::uint8_t> cropped(std::size_t(box.size().prod()));
    for (int k = 0; k < box.size().z(); ++k)
      for (int j = 0; j < box.size().y(); ++j)
        for (int i = 0; i < box.size().x(); ++i)
          cropped[std::size_t(i + box.size().x() * (j + box.size().y() * k))] = inside[l.index(box.lo.x() + i, box.lo.y() + j, box.lo.z() + k)];
    zone = dilateBox(cropped, box.size(), 4);
  }
  int exactCount = 0;
  for (const auto* far : {&flesh, &outside, &slab}) {
    volume::DenseField crop;
    double depth = 0, nearest = 0;
    const bool exact = croppedBoundaryDistance(l, box, zone, *far, inside, crop, depth, nearest);
    double fullDepth = 0;
    const volume::DenseField full = boundaryDistance(l, *far, inside, fullDepth);
    double fullNearest = 1e300;
    for (std::size_t v = 0; v < l.count(); ++v)
      if (inside[v]) fullNearest = std::min(fullNearest, double(full.values[v]));
    if (exact) {
      ++exactCount;
      EXPECT_EQ(depth, fullDepth);
      EXPECT_EQ(nearest, fullNearest);
      for (int k = 0; k < box.size().z(); ++k)
        for (int j = 0; j < box.size().y(); ++j)
          for (int i = 0; i < box.size().x(); ++i)
            if (zone[std::size_t(i + box.size().x() * (j + box.size().y() * k))]) {
              const std::size_t v = l.index(box.lo.x() + i, box.lo.y() + j, box.lo.z() + k);
              ASSERT_EQ(crop.values[v], full.values[v]) << i << " " << j << " " << k;
            }
    } else {
      // What the crop decides about touching holds on the whole lattice.
      const double touch = 1.5 * l.transform.voxelSize;
      if (nearest > touch) EXPECT_GT(fullNearest, touch);
      EXPECT_GE(nearest, fullNearest);
    }
    if (far == &flesh) EXPECT_TRUE(exact);            // it encloses the stone
    if (far == &outside) EXPECT_GT(nearest, 10 * l.transform.voxelSize);  // far beyond the flesh
    if (far == &slab) EXPECT_FALSE(exact);            // deep stone voxels are nearer the box's faces
  }
  EXPECT_EQ(exactCount, 1);
  // A stone region analysed as a whole: the flesh guides it (the outside does not touch it).
  GuideBoundary fleshBoundary{"flesh", flesh}, outsideBoundary{"outside", outside};
  const GuideAnalysis a = analyzeExamples(l, inside, {outsideBoundary, fleshBoundary}, {fixtures::dab(stone + Vec3(0.1, 0, 0)), fixtures::dab(stone - Vec3(0, 0.1, 0))});
  EXPECT_EQ(a.boundaryNames, std::vector<std::string>({"flesh"}));
  EXPECT_NEAR(a.depths[0], 0.2, 1.5 * l.transform.voxelSize);
  EXPECT_NEAR(a.examples[0].field, 0.5, 0.1);
}

TEST(ParticleSynthesis, FastEqualsTheLiteralAlgorithm) {
  const BallDomain d(64);
  // Dabs at depth 0.4 and two fibers at depth 0.65, each group 0.08 apart (2.6 voxels).
  std::vector<model::ParticleExample> ex = fixtures::dabArc(0.6, 0.08, 3);
  ex.push_back(fixtures::fiber(Vec3(0, -0.3, 0), Vec3(0, -0.4, 0.05)));
  ex.push_back(fixtures::fiber(Vec3(0.08, -0.3, 0), Vec3(0.08, -0.4, 0.05)));
  const GuideAnalysis a = analyzeExamples(d.lattice, d.inside, d.boundaries, ex);
  SynthesisOptions o;
  o.seed = 42;
  SynthesisStats fastStats, refStats;
  const model::ParticleSet fast = synthesizeParticles(inputOf(d, a, ex), o, &fastStats);
  const model::ParticleSet ref = synthesizeParticlesReference(inputOf(d, a, ex), o, &refStats);
  ASSERT_GT(fast.particles.size(), 100u);
  ASSERT_EQ(fast.particles.size(), ref.particles.size());
  Digest df, dr;
  fast.digest(df);
  ref.digest(dr);
  EXPECT_EQ(df.result(), dr.result());
  EXPECT_EQ(fastStats.candidates, refStats.candidates);
  EXPECT_FALSE(fastStats.hitLimit);
}

TEST(ParticleSynthesis, SpacingFollowsTheExampleDensity) {
  const BallDomain d(96);
  const double spacing = 0.1;  // about 4.8 voxels
  const std::vector<model::ParticleExample> ex = fixtures::dabArc(0.6, spacing, 4);
  const GuideAnalysis a = analyzeExamples(d.lattice, d.inside, d.boundaries, ex);
  const model::ParticleSet s = synthesizeParticles(inputOf(d, a, ex));
  ASSERT_GT(s.particles.size(), 200u);
  const double density = a.examples[0].density;
  const std::vector<double> nn = fixtures::nearestDistances(s);
  const double med = fixtures::median(nn);
  EXPECT_GE(med, 0.8 * density);
  EXPECT_LE(med, 1.25 * density);
  // None closer than the disabled radius (the examples' own spacing on their arc aside).
  for (std::size_t i = ex.size(); i < nn.size(); ++i) EXPECT_GE(nn[i], density - 1e-9) << "particle " << i;
}

TEST(ParticleSynthesis, TwoLayersGiveTwoLayersAndNothingBetween) {
  const BallDomain d(80);
  std::vector<model::ParticleExample> ex = fixtures::dabArc(0.8, 0.1, 3);  // depth 0.2
  for (auto& e : fixtures::dabArc(0.45, 0.1, 3)) ex.push_back(e);        // depth 0.55
  const GuideAnalysis a = analyzeExamples(d.lattice, d.inside, d.boundaries, ex);
  const model::ParticleSet s = synthesizeParticles(inputOf(d, a, ex));
  std::size_t layer[2] = {0, 0};
  for (const auto& p : s.particles) {
    const double depth = 1.0 - p.position.norm();
    const bool shallow = std::abs(depth - 0.2) < 1.5 * d.lattice.transform.voxelSize;
    const bool deep = std::abs(depth - 0.55) < 1.5 * d.lattice.transform.voxelSize;
    EXPECT_TRUE(shallow || deep) << "a particle between the layers, at depth " << depth;
    layer[0] += shallow;
    layer[1] += deep;
    // Its field value is an example's, within the example's half-voxel window.
    const auto& e = a.examples[p.example];
    EXPECT_LE(std::abs(p.field - e.field), e.tolerance + 1e-6);
  }
  // The outer layer has the larger area: more particles.
  EXPECT_GT(layer[0], 100u);
  EXPECT_GT(layer[1], 30u);
  EXPECT_GT(layer[0], layer[1]);
}

TEST(ParticleSynthesis, RadialFibersStayRadial) {
  const BallDomain d(96);
  // Fibers drawn outward at depth 0.4, 0.12 apart: at 180 degrees to grad D_f (inward).
  std::vector<model::ParticleExample> ex;
  for (int i = 0; i < 3; ++i) {
    const double ang = i * 0.2;
    const Vec3 dir(std::cos(ang), std::sin(ang), 0);
    ex.push_back(fixtures::fiber(0.55 * dir, 0.65 * dir, 0.02));
  }
  const GuideAnalysis a = analyzeExamples(d.lattice, d.inside, d.boundaries, ex);
  const model::ParticleSet s = synthesizeParticles(inputOf(d, a, ex));
  ASSERT_GT(s.particles.size(), 50u);
  std::vector<double> errors;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    const auto pts = s.worldPoints(i);
    const Vec3 axis = (pts.back() - pts.front()).normalized();
    const Vec3 radial = s.particles[i].position.normalized();
    errors.push_back(std::acos(std::clamp(axis.dot(radial), -1.0, 1.0)) * 180 / M_PI);
  }
  EXPECT_LT(fixtures::median(errors), 5.0);
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() * 9 / 10], 10.0);  // nine in ten within 10 degrees
}

TEST(ParticleSynthesis, FillsTheRegionUntilNoVoxelCanBeChosen) {
  const BallDomain d(40);
  const std::vector<model::ParticleExample> ex = fixtures::dabArc(0.6, 0.15, 3);
  const GuideAnalysis a = analyzeExamples(d.lattice, d.inside, d.boundaries, ex);
  const model::ParticleSet s = synthesizeParticles(inputOf(d, a, ex));
  EXPECT_EQ(selectableLeft(d, a, s), 0u);
  for (const auto& p : s.particles) {
    const Vec3 v = d.lattice.transform.toVoxel(p.position);
    EXPECT_TRUE(d.inside[d.lattice.index(int(std::lround(v.x())), int(std::lround(v.y())), int(std::lround(v.z())))]);
  }
  // A limit stops it early, and says so.
  SynthesisOptions o;
  o.maxParticles = 5;
  SynthesisStats stats;
  EXPECT_EQ(synthesizeParticles(inputOf(d, a, ex), o, &stats).particles.size(), ex.size() + 5);
  EXPECT_TRUE(stats.hitLimit);
}

TEST(ParticleSynthesis, SameSeedSameParticlesAndCancelThrows) {
  const BallDomain d(40);
  const std::vector<model::ParticleExample> ex = fixtures::dabArc(0.6, 0.1, 3);
  const GuideAnalysis a = analyzeExamples(d.lattice, d.inside, d.boundaries, ex);
  SynthesisOptions o;
  o.seed = 9;
  auto digestOf = [](const model::ParticleSet& s) {
    Digest dg;
    s.digest(dg);
    return dg.result();
  };
  const auto first = digestOf(synthesizeParticles(inputOf(d, a, ex), o));
  EXPECT_EQ(first, digestOf(synthesizeParticles(inputOf(d, a, ex), o)));
  o.seed = 10;
  EXPECT_NE(first, digestOf(synthesizeParticles(inputOf(d, a, ex), o)));
  o.progress = [](double, std::string_view) { return false; };
  try {
    synthesizeParticles(inputOf(d, a, ex), o);
    ADD_FAILURE() << "a cancelled synthesis returned";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Cancelled);
  }
}
