// Studio's frame: the renderer drawing a sketched model (a blob Created at 256^3, the volume
// filled) at 1280 x 800 through a headless EGL context, as Studio's window draws it (toon
// shading, silhouettes, hidden lines, one sample per pixel). On a machine without a GPU this is Mesa's
// llvmpipe, the renderer Studio's tests run on.

#include <benchmark/benchmark.h>
#include <epoxy/gl.h>

#include <memory>

#include "cutaway/model/operation.h"
#include "cutaway/model/particles.h"
#include "cutaway/render/renderer.h"
#include "fixtures/sketch_fixtures.h"

using namespace cutaway;

namespace {

struct Scene {
  std::unique_ptr<render::HeadlessContext> context;
  std::unique_ptr<render::Renderer> renderer;
  model::Model model;
  geometry::Camera camera;
  GLuint fbo = 0, tex = 0;
};

Scene* scene(int resolution) {
  static std::unique_ptr<Scene> s;
  static int built = 0;
  if (s && built == resolution) return s.get();
  s = std::make_unique<Scene>();
  s->context = std::make_unique<render::HeadlessContext>();
  s->renderer = std::make_unique<render::Renderer>();
  const geometry::Camera drawn = fixtures::frontCamera(600);
  model::applyOperation(s->model, model::Operation{"create", {fixtures::circleStroke(200, 300, 300, false, 160, 0.1, 3)}, drawn,
                                                   {{"resolution", resolution}}});
  s->camera = geometry::Camera::framing(s->model.bounds().lo, s->model.bounds().hi, 30, 20, 1280, 800);
  glGenFramebuffers(1, &s->fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, s->fbo);
  glGenTextures(1, &s->tex);
  glBindTexture(GL_TEXTURE_2D, s->tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 1280, 800, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, s->tex, 0);
  s->renderer->setModel(s->model);
  built = resolution;
  return s.get();
}

}  // namespace

static void BM_Studio_Frame(benchmark::State& state) {
  Scene* s = nullptr;
  try {
    s = scene(int(state.range(0)));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  render::RenderOptions options;
  options.toon = true;
  options.supersample = int(state.range(1));
  options.silhouettes = state.range(2) != 0;
  options.hiddenLines = state.range(3) != 0;       // Studio's default: on
  if (state.range(4) != 0) options.xray = 0.4f;  // Studio's X-ray (Alt+Z)
  for (auto _ : state) {
    s->renderer->setModel(s->model);  // Studio calls it every frame; unchanged surfaces are not re-sent
    s->renderer->draw(s->camera, options, s->fbo);
    glFinish();
  }
  state.counters["triangles"] = double(s->model.triangleCount());
}
// Args: resolution, supersample, silhouettes, hidden lines, X-ray. Studio draws {256, 1, 1, 1, 0}.
BENCHMARK(BM_Studio_Frame)
    ->Args({256, 1, 1, 1, 0})
    ->Args({256, 1, 1, 0, 0})
    ->Args({256, 1, 1, 1, 1})
    ->Args({256, 2, 1, 1, 0})
    ->Args({256, 1, 0, 0, 0})
    ->Args({32, 1, 1, 1, 0})
    ->Unit(benchmark::kMillisecond)->Iterations(20)->Repetitions(3)->ReportAggregatesOnly(true);

// 100,000 color particles in a ball (half dabs, half five-point strokes: 300k sample points),
// drawn at 960 x 720 with 2x supersampling as `cutaway render` does: 0 none, 1 billboards,
// 2 capsules (render::ParticleDisplay). Moved here from the renderer tests (a timing).
static void BM_RenderParticles(benchmark::State& state) {
  scene(32);  // the headless context
  static model::Model m = [] {
    model::ParticleSet set;
    set.shapes.push_back({{Vec3::Zero()}, 0.02, 0.0});
    set.shapes.push_back({{Vec3(-0.04, 0, 0), Vec3(-0.02, 0, 0), Vec3::Zero(), Vec3(0.02, 0, 0), Vec3(0.04, 0, 0)}, 0.02, 0.5});
    std::uint64_t seed = 12345;
    auto uniform = [&] {
      seed = seed * 6364136223846793005ull + 1442695040888963407ull;
      return double(seed >> 11) / double(1ull << 53);
    };
    while (set.particles.size() < 100000) {
      const Vec3 p(2 * uniform() - 1, 2 * uniform() - 1, 2 * uniform() - 1);
      if (p.norm() > 1) continue;
      model::Particle q;
      q.position = 1.4 * p;
      q.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(6.28 * uniform(), Vec3(uniform() - 0.5, uniform() - 0.5, uniform() - 0.5).normalized()));
      q.color = Color{0.9f, 0.5f, 0.1f, 1};
      q.example = std::uint32_t(set.particles.size() % 2);
      set.particles.push_back(q);
    }
    model::Model model;
    model::applyOperation(model, model::Operation{"add_primitive", {}, std::nullopt, {{"shape", "sphere"}, {"radius", 1.0}, {"name", "ball"}}});
    model.region("ball").derived.set(std::make_shared<const model::ParticleSet>(std::move(set)));
    return model;
  }();
  static render::Renderer renderer;
  renderer.setModel(m);
  const geometry::Camera cam = geometry::Camera::framing(Vec3(-1.5, -1.5, -1.5), Vec3(1.5, 1.5, 1.5), 35, 25, 960, 720);
  render::RenderOptions opt;
  opt.particles = render::ParticleDisplay(state.range(0));
  benchmark::DoNotOptimize(renderer.renderImage(cam, opt));  // shaders compiled, buffers uploaded
  for (auto _ : state) benchmark::DoNotOptimize(renderer.renderImage(cam, opt));
}
BENCHMARK(BM_RenderParticles)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(5)->Repetitions(3)->ReportAggregatesOnly(true);
