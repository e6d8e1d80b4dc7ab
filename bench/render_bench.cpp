// Studio's frame: the renderer drawing a sketched model (a blob Created at 256^3, the volume
// filled) at 1280 x 800 through a headless EGL context, as Studio's window draws it (toon
// shading, silhouettes, one sample per pixel). On a machine without a GPU this is Mesa's
// llvmpipe, the renderer Studio's tests run on.

#include <benchmark/benchmark.h>
#include <epoxy/gl.h>

#include <memory>

#include "cutaway/model/operation.h"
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
  for (auto _ : state) {
    s->renderer->setModel(s->model);  // Studio calls it every frame; unchanged surfaces are not re-sent
    s->renderer->draw(s->camera, options, s->fbo);
    glFinish();
  }
  state.counters["triangles"] = double(s->model.triangleCount());
}
BENCHMARK(BM_Studio_Frame)->Args({256, 1, 1})->Args({256, 2, 1})->Args({256, 1, 0})->Args({32, 1, 1})->Unit(benchmark::kMillisecond)->Iterations(20)->Repetitions(3)->ReportAggregatesOnly(true);
