// Paint module: particle synthesis (owada2008 section 7.2), the fast synthesizer against the
// literal algorithm, the solid-texture bake and a cut colored from it. Targets in issue 13: at
// least 100,000 particles/s at 128 voxels, 50,000 at 256, 25,000 at 512 (examples about 3
// voxels apart); a 256^3 bake <= 200 ms; a textured cut at cap grid 1024 <= 5 ms more than the
// same cut untextured.

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>

#include "cutaway/cut/model_cut.h"
#include "cutaway/geometry/primitives.h"
#include "cutaway/model/operation.h"
#include "cutaway/paint/solid_texture.h"
#include "paint/paint_test_util.h"

using namespace cutaway;
using namespace cutaway::paint;

namespace {

// A ball filled uniformly: pairs of dabs 3 voxels apart, at depths 3 voxels apart from just
// under the skin to near the center (one layer per pair).
struct FilledBall {
  fixtures::BallDomain domain;
  std::vector<model::ParticleExample> examples;
  GuideAnalysis analysis;

  explicit FilledBall(int resolution) : domain(resolution) {
    const double spacing = 3.0 * 2.0 / resolution;
    for (double depth = 1.5 * spacing; depth < 0.9; depth += spacing) {
      const double r = 1.0 - depth;
      for (int i = 0; i < 2; ++i) {
        const double a = 0.5 + i * spacing / r;
        examples.push_back(fixtures::dab(Vec3(r * std::cos(a), r * std::sin(a), 0.0), 0.5 * spacing));
      }
    }
    analysis = analyzeExamples(domain.lattice, domain.inside, domain.boundaries, examples);
  }
  SynthesisInput input() const { return SynthesisInput{&domain.lattice, &domain.inside, &analysis, &examples}; }
};

const FilledBall& filledBall(int resolution) {
  static std::map<int, std::unique_ptr<FilledBall>> cache;
  auto& p = cache[resolution];
  if (!p) p = std::make_unique<FilledBall>(resolution);
  return *p;
}

}  // namespace

static void BM_ParticleSynthesis(benchmark::State& state) {
  const FilledBall& ball = filledBall(int(state.range(0)));
  ParticleSynthesizer synthesizer;
  model::ParticleSet out;
  SynthesisStats stats;
  synthesizer.synthesize(ball.input(), {}, out, &stats);  // buffers mapped once
  std::size_t particles = 0;
  for (auto _ : state) {
    synthesizer.synthesize(ball.input(), {}, out, &stats);
    particles += stats.synthesized;
  }
  state.counters["particles"] = double(stats.synthesized);
  state.counters["particles_per_second"] = benchmark::Counter(double(particles), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ParticleSynthesis)->Arg(64)->Arg(128)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);

static void BM_ParticleSynthesisReference(benchmark::State& state) {
  const FilledBall& ball = filledBall(int(state.range(0)));
  SynthesisOptions o;
  o.maxParticles = 2000;  // the literal algorithm scans every voxel for each particle
  std::size_t particles = 0;
  SynthesisStats stats;
  for (auto _ : state) {
    benchmark::DoNotOptimize(synthesizeParticlesReference(ball.input(), o, &stats));
    particles += stats.synthesized;
  }
  state.counters["particles_per_second"] = benchmark::Counter(double(particles), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ParticleSynthesisReference)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

static void BM_BakeSolidTexture(benchmark::State& state) {
  const int res = int(state.range(0));
  const FilledBall& ball = filledBall(128);
  const model::ParticleSet particles = synthesizeParticles(ball.input());
  geometry::Box3 box;
  box.extend(Vec3::Constant(-1));
  box.extend(Vec3::Constant(1));
  BakeOptions o;
  o.resolution = res;
  for (auto _ : state) benchmark::DoNotOptimize(bakeSolidTexture(particles, box, box, Color{0.2f, 0.6f, 0.3f, 1}, o));
  state.counters["particles"] = double(particles.particles.size());
}
BENCHMARK(BM_BakeSolidTexture)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

// One cut of a painted ball at cap grid 1024, with (1) and without (0) its solid texture.
static void BM_CutSolidTexture(benchmark::State& state) {
  static model::Model ball = [] {
    model::Model m;
    model::Region r;
    r.name = "ball";
    r.surface = std::make_shared<const geometry::Mesh>(geometry::makeUvSphere(1.0, 128, 64));
    m.add(std::move(r));
    auto op = [&](const char* type, nlohmann::json p) { model::applyOperation(m, model::Operation{type, {}, std::nullopt, std::move(p)}); };
    op("voxelize_region", {{"region", "ball"}, {"resolution", 128}});
    for (int i = 0; i < 3; ++i) op("paint", {{"points", {{0.6 * std::cos(i * 0.05), 0.6 * std::sin(i * 0.05), 0.0}}}, {"width", 0.02}});
    op("multiply", {{"resolution", 128}, {"texture_resolution", 256}});
    return m;
  }();
  model::Model m = ball;
  if (state.range(0) == 0) m.region("ball").derived.reset<volume::SolidTexture>();
  cut::ModelCutOptions o;
  o.capGrid = 1024;
  cut::ModelCutter cutter(m, o);
  const std::vector<geometry::Plane> planes{geometry::Plane{Vec3(0, 0, 1), -0.1}};
  model::Model target = m;
  cutter.cut(planes, target);  // buffers mapped once
  for (auto _ : state) {
    target = m;
    cutter.cut(planes, target);
  }
}
BENCHMARK(BM_CutSolidTexture)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
