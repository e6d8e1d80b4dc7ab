// cutaway-studio: the desktop application (GLFW window, OpenGL 3.3 core, Dear ImGui).

#include <epoxy/gl.h>
// GLFW after epoxy, and without its own GL header.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_internal.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/image.h"
#include "cutaway/operations.h"
#include "cutaway/render/renderer.h"
#include "cutaway/version.h"
#include "studio_app.h"
#include "input_queue.h"
#include "ui.h"

namespace fs = std::filesystem;
using namespace cutaway;
using namespace cutaway::studio;

namespace {

StudioApp* gApp = nullptr;
UiState* gUi = nullptr;
// The pointer position of the last motion event. glfwGetCursorPos asks the X server for the
// pointer's position now, which is already ahead of the queued events on a fast stroke.
Vec2 gPointer = Vec2::Zero();

bool uiWantsMouse() { return ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse; }

// Window coordinates to framebuffer pixels (they differ on high-DPI screens).
Vec2 toPixels(GLFWwindow* w, double x, double y) {
  int ww, wh, fw, fh;
  glfwGetWindowSize(w, &ww, &wh);
  glfwGetFramebufferSize(w, &fw, &fh);
  return Vec2(x * fw / std::max(ww, 1), y * fh / std::max(wh, 1));
}

void onMouseButton(GLFWwindow* w, int button, int action, int mods) {
  if (!gApp) return;
  MouseButton b = button == GLFW_MOUSE_BUTTON_RIGHT ? MouseButton::Right : button == GLFW_MOUSE_BUTTON_MIDDLE ? MouseButton::Middle : MouseButton::Left;
  const Vec2 p = gPointer;
  gApp->shiftHeld = (mods & GLFW_MOD_SHIFT) != 0;
  if (action == GLFW_PRESS) {
    if (!uiWantsMouse()) gApp->mouseDown(b, p.x(), p.y());
  } else {
    gApp->mouseUp(b, p.x(), p.y());
  }
}

void onCursor(GLFWwindow* w, double x, double y) {
  if (!gApp) return;
  const Vec2 p = toPixels(w, x, y);
  gPointer = p;
  gApp->mouseMove(p.x(), p.y());
}

void onScroll(GLFWwindow*, double, double dy) {
  if (gApp && !uiWantsMouse()) gApp->scroll(dy);
}

void onDrop(GLFWwindow*, int count, const char** paths) {
  if (!gApp) return;
  for (int i = 0; i < count; ++i) gApp->requestOpen(paths[i]);
}

// Keys and characters wait in an InputQueue until Dear ImGui can tell them apart (input_queue.h):
// each frame delivers its share before it starts, the shortcuts with the key presses.
InputQueue gInput;

void onKey(GLFWwindow*, int key, int scancode, int action, int mods) {
  // Repeats of a held key: Dear ImGui repeats from the key's down time itself and the backend
  // ignores them; queued, each would take a frame and hold back what follows.
  if (action == GLFW_REPEAT) return;
  gInput.push(InputEvent{InputEvent::Kind::Key, key, scancode, action, mods, 0});
}

void onChar(GLFWwindow*, unsigned codepoint) { gInput.push(InputEvent{InputEvent::Kind::Char, 0, 0, 0, 0, codepoint}); }

void deliverInput(GLFWwindow* window) {
  for (const InputEvent& e : gInput.takeFrame()) {
    if (e.kind == InputEvent::Kind::Char) {
      ImGui_ImplGlfw_CharCallback(window, e.codepoint);
      continue;
    }
    ImGui_ImplGlfw_KeyCallback(window, e.key, e.scancode, e.action, e.mods);
    if (e.action == GLFW_PRESS && gApp && gUi) handleKey(*gApp, *gUi, e.key, e.mods);
  }
}

void onClose(GLFWwindow* w) {
  if (!gApp) return;
  glfwSetWindowShouldClose(w, GLFW_FALSE);  // ask first when there are unsaved changes
  gApp->requestQuit();
}

void writeScreenshot(const fs::path& path, int w, int h, StudioApp& app) {
  io::Image img(w, h);
  std::vector<std::uint8_t> rows(img.rgba.size());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  const std::size_t stride = std::size_t(w) * 4;
  for (int y = 0; y < h; ++y) std::copy_n(rows.data() + std::size_t(h - 1 - y) * stride, stride, img.rgba.data() + std::size_t(y) * stride);
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
  try {
    io::writeFileAtomic(path, io::encodePng(img));
    app.note("Screenshot saved to " + path.string());
  } catch (const std::exception& e) {
    app.error(e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  cutaway::registerBuiltinOperations();
  CLI::App cli{"Cutaway Studio: sketch solids with insides, cut them open, explore them"};
  std::vector<std::string> files;
  bool cutTool = false;
  std::string capImages, home, size = "1280x800";
  cli.add_option("files", files, "a Document (.json) to open, or meshes (.obj .ply .stl .glb) or label maps (.nrrd: a region per label) to import: the first is the outer surface")->check(CLI::ExistingFile);
  cli.add_flag("--cut", cutTool, "start in the cut explorer");
  cli.add_option("--cap-images", capImages, "X.png,Y.png,Z.png: cap texture images on the x, y and z planes (cut explorer)");
  cli.add_option("--home", home, "folder for the recovery file and recent files (default ~/.local/state/cutaway-studio)");
  cli.add_option("--size", size, "window size WxH (default 1280x800)");
  int resolution = 256;
  cli.add_option("--resolution", resolution, "voxels on a side of a new sketch's volume (default 256)")->check(CLI::Range(16, 512));
  cli.set_version_flag("--version", std::string("cutaway-studio ") + CUTAWAY_VERSION);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : 2;
  }
  int width = 1280, height = 800;
  if (std::sscanf(size.c_str(), "%dx%d", &width, &height) != 2 || width < 320 || height < 240 || width > 8192 || height > 8192) {
    std::cerr << "cutaway-studio: --size must be WxH with W in [320, 8192] and H in [240, 8192], got '" << size << "'\n";
    return 2;
  }
  StudioSettings settings;
  // Only the window layer reads the environment; the logic gets it as settings.
  settings.trace = std::getenv("CUTAWAY_STUDIO_TRACE") != nullptr;
  std::array<fs::path, 3>& images = settings.capImages;
  if (!capImages.empty()) {
    std::stringstream ss(capImages);
    std::string item;
    int k = 0;
    while (std::getline(ss, item, ',')) {
      if (k >= 3) break;
      images[k++] = item;
    }
    if (k != 3 || std::getline(ss, item, ',')) {
      std::cerr << "cutaway-studio: --cap-images takes three image files X,Y,Z, got '" << capImages << "'\n";
      return 2;
    }
    for (const auto& p : images)
      if (!fs::exists(p)) {
        std::cerr << "cutaway-studio: --cap-images: no such file '" << p.string() << "'\n";
        return 2;
      }
  }

  std::vector<std::string> documents, meshes;
  for (const auto& f : files) {
    (io::lowerExtension(f) == ".json" ? documents : meshes).push_back(f);
  }
  if (documents.size() > 1 || (!documents.empty() && !meshes.empty())) {
    std::cerr << "cutaway-studio: give one Document (.json) or any number of meshes, not both\n";
    return 2;
  }

  glfwSetErrorCallback([](int code, const char* text) { std::cerr << "cutaway-studio: GLFW error " << code << ": " << text << "\n"; });
  if (!glfwInit()) {
    std::cerr << "cutaway-studio: cannot open a window (no display? set DISPLAY, or run it under xvfb-run)\n";
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GL_TRUE);
  GLFWwindow* window = glfwCreateWindow(width, height, "Cutaway Studio", nullptr, nullptr);
  if (!window) {
    std::cerr << "cutaway-studio: cannot create an OpenGL 3.3 core window\n";
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);

  int result = 0;
  {
    int fw, fh;
    glfwGetFramebufferSize(window, &fw, &fh);
    StudioOptions options;
    options.home = home;
    options.viewWidth = fw;
    options.viewHeight = fh;
    options.sketchResolution = resolution;
    StudioApp app(options, settings);
    gApp = &app;
    // A Document opens in the background (the window shows its progress; tools wait meanwhile,
    // so the cut explorer comes first); meshes import at once, and the explorer's first plane
    // faces the framed view.
    if (cutTool && !documents.empty()) app.setTool(1);
    if (!documents.empty()) app.open(documents[0]);
    for (const auto& f : meshes) app.importMesh(f);
    if (!meshes.empty()) app.frame();
    if (cutTool && documents.empty()) app.setTool(1);

    glfwSetMouseButtonCallback(window, onMouseButton);
    glfwSetCursorPosCallback(window, onCursor);
    glfwSetScrollCallback(window, onScroll);
    glfwSetDropCallback(window, onDrop);
    glfwSetWindowCloseCallback(window, onClose);

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // the layout is fixed; nothing to remember
    ImGui::StyleColorsLight();
    ImGui::GetStyle().WindowRounding = 4;
    ImGui::GetStyle().FrameRounding = 3;
    ImGui_ImplGlfw_InitForOpenGL(window, true);  // chains to the callbacks above
    ImGui_ImplOpenGL3_Init("#version 330 core");
    glfwSetKeyCallback(window, onKey);  // replace the backend's: deliverInput forwards to them
    glfwSetCharCallback(window, onChar);

    render::Renderer renderer;
    UiState ui;
    gUi = &ui;
    std::string windowTitle = "Cutaway Studio";
    const auto t0 = std::chrono::steady_clock::now();
    auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    while (!app.quitRequested()) {
      // Sleep until input when nothing moves (software GL costs a core per frame).
      const double waitStart = seconds();
      if (app.animating() || app.job() || !gInput.empty()) glfwPollEvents();
      else glfwWaitEventsTimeout(0.25);
      deliverInput(window);
      const double start = seconds();
      // Where a slow frame's time went (CUTAWAY_STUDIO_TRACE): the input handlers (operations
      // run from keys), the interface (operations run from buttons), the upload, the drawing.
      double uiDone = 0, uploaded = 0, drawn = 0;
      app.update(start);
      int fw2, fh2;
      glfwGetFramebufferSize(window, &fw2, &fh2);
      if (fw2 < 1 || fh2 < 1) continue;
      app.setViewSize(fw2, fh2);

      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      try {
        drawUi(app, ui);
      } catch (const std::exception& e) {
        app.error(std::string("Internal error (please report it): ") + e.what());
        ImGui::ErrorCheckEndFrameRecover(nullptr);  // close the windows the exception left open
      }
      ImGui::Render();
      uiDone = seconds();

      const model::Model& shown = app.displayModel();
      ui.triangles = 0;
      for (const auto& r : shown.regions())
        if (r.visible && r.surface) ui.triangles += r.surface->triangles.size();
      try {
        renderer.setModel(shown);
        uploaded = seconds();
        render::RenderOptions ro;
        ro.toon = app.toon;
        ro.silhouettes = app.silhouettes;
        ro.hiddenLines = app.hiddenLines && !app.interacting();
        if (app.xray) ro.xray = 0.4f;
        ro.particles = render::ParticleDisplay(app.particles);
        ro.supersample = 1;  // interactive: one sample per pixel keeps llvmpipe fluid
        ro.clipPlanes = app.displayClipPlanes();
        renderer.draw(app.camera(), ro, 0);
        if (settings.trace) glFinish();  // the drawing's own time (else the swap waits for it)
        drawn = seconds();
      } catch (const std::exception& e) {
        app.error(std::string("Drawing failed: ") + e.what());
      }
      glViewport(0, 0, fw2, fh2);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      if (ui.screenshot) {
        writeScreenshot(*ui.screenshot, fw2, fh2, app);
        ui.screenshot.reset();
      }
      glfwSwapBuffers(window);
      const std::string title = "Cutaway Studio - " + (app.documentPath().empty() ? std::string("untitled") : app.documentPath().filename().string()) +
                                (app.dirty() ? " *" : "");
      if (title != windowTitle) glfwSetWindowTitle(window, (windowTitle = title).c_str());
      ui.frameMs = (seconds() - start) * 1000.0;
      if (settings.trace && (ui.frameMs > 250 || start - waitStart > 0.3))
        std::fprintf(stderr, "slow frame: events %.0f ms (of which waiting for them), ui %.0f, upload %.0f, draw %.0f, rest %.0f\n", (start - waitStart) * 1e3,
                     (uiDone - start) * 1e3, (uploaded - uiDone) * 1e3, (drawn - uploaded) * 1e3, (seconds() - drawn) * 1e3);
    }
    app.shutdown();
    gApp = nullptr;
    gUi = nullptr;
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  glfwDestroyWindow(window);
  glfwTerminate();
  return result;
}
