#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstring>
#include <string>

#include "cutaway/error.h"
#include "cutaway/render/renderer.h"

namespace cutaway::render {

namespace {

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = std::strstr(list, name); p; p = std::strstr(p + 1, name))
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

[[noreturn]] void unsupported(const std::string& what) {
  throw Error(ErrorCode::Unsupported, "headless rendering unavailable: " + what +
                                          " (install libegl1, libegl-mesa0 and libgl1-mesa-dri)");
}

}  // namespace

HeadlessContext::HeadlessContext() {
  const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  EGLDisplay dpy = EGL_NO_DISPLAY;
  // Mesa's surfaceless platform needs neither an X server nor a GPU.
  if (hasExtension(clientExt, "EGL_MESA_platform_surfaceless") && hasExtension(clientExt, "EGL_EXT_platform_base"))
    dpy = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (dpy == EGL_NO_DISPLAY) dpy = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (dpy == EGL_NO_DISPLAY) unsupported("no EGL display");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) unsupported("eglInitialize failed");
  if (!eglBindAPI(EGL_OPENGL_API)) {
    eglTerminate(dpy);
    unsupported("EGL cannot bind desktop OpenGL");
  }
  const EGLint configAttribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                  EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(dpy, configAttribs, &config, 1, &count) || count == 0) config = nullptr;
  if (!config && !hasExtension(eglQueryString(dpy, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) {
    eglTerminate(dpy);
    unsupported("no EGL config for OpenGL");
  }
  const EGLint ctxAttribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext ctx = eglCreateContext(dpy, config ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, ctxAttribs);
  if (ctx == EGL_NO_CONTEXT) {
    eglTerminate(dpy);
    unsupported("cannot create an OpenGL 3.3 core context");
  }
  if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    eglDestroyContext(dpy, ctx);
    eglTerminate(dpy);
    unsupported("cannot make a surfaceless context current");
  }
  mDisplay = dpy;
  mContext = ctx;
}

HeadlessContext::~HeadlessContext() {
  auto dpy = static_cast<EGLDisplay>(mDisplay);
  eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(dpy, static_cast<EGLContext>(mContext));
  eglTerminate(dpy);
}

std::string HeadlessContext::rendererName() const {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "unknown";
}

io::Image renderHeadless(const model::Model& model, const geometry::Camera& camera, const RenderOptions& options) {
  HeadlessContext context;
  Renderer renderer;
  renderer.setModel(model);
  return renderer.renderImage(camera, options);
}

}  // namespace cutaway::render
